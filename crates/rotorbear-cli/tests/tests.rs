//! Integration tests of the `rotorbear` binary.
