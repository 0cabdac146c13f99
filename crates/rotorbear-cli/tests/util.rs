//! Running the `rotorbear` binary in tests (as ripgrep's `tests/util.rs`): a [`Cmd`] builder
//! whose finishing methods check the outcome and show the command line and its standard error
//! when it is not the expected one.

use std::ffi::{OsStr, OsString};
use std::path::Path;
use std::process::{Command, Output};

/// `rotorbear` with `words` (split at spaces) as its first arguments; add more with
/// [`Cmd::arg`], [`Cmd::words`] or [`Cmd::out`], then run it with [`Cmd::ok`],
/// [`Cmd::fails`], [`Cmd::exits`] or [`Cmd::output`].
pub fn rotorbear(words: &str) -> Cmd {
    Cmd {
        args: Vec::new(),
        env: Vec::new(),
    }
    .words(words)
}

/// A `rotorbear` command line to run.
#[derive(Debug, Clone)]
pub struct Cmd {
    args: Vec<OsString>,
    env: Vec<(OsString, OsString)>,
}

impl Cmd {
    /// One more argument, as it is (a path, or a value with spaces).
    pub fn arg(mut self, arg: impl AsRef<OsStr>) -> Self {
        self.args.push(arg.as_ref().to_os_string());
        self
    }

    /// More arguments, as they are.
    pub fn args<I: IntoIterator<Item = S>, S: AsRef<OsStr>>(mut self, args: I) -> Self {
        self.args
            .extend(args.into_iter().map(|a| a.as_ref().to_os_string()));
        self
    }

    /// More arguments, `words` split at spaces.
    pub fn words(self, words: &str) -> Self {
        self.args(words.split_whitespace())
    }

    /// `--out DIR`.
    pub fn out(self, dir: impl AsRef<Path>) -> Self {
        self.arg("--out").arg(dir.as_ref())
    }

    /// An environment variable of the run.
    pub fn env(mut self, key: impl AsRef<OsStr>, value: impl AsRef<OsStr>) -> Self {
        self.env
            .push((key.as_ref().to_os_string(), value.as_ref().to_os_string()));
        self
    }

    /// The command, to spawn (for the tests that stop it midway).
    pub fn command(&self) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_rotorbear"));
        c.args(&self.args);
        for (k, v) in &self.env {
            c.env(k, v);
        }
        c
    }

    /// The command line, for messages.
    fn shown(&self) -> String {
        let args: Vec<_> = self.args.iter().map(|a| a.to_string_lossy()).collect();
        format!("rotorbear {}", args.join(" "))
    }

    /// Runs it to its end, whatever the outcome.
    pub fn output(&self) -> Output {
        self.command().output().expect("the rotorbear binary runs")
    }

    /// Runs it and checks it succeeded.
    pub fn ok(&self) -> Output {
        let o = self.output();
        assert!(
            o.status.success(),
            "{}: {:?}\n{}",
            self.shown(),
            o.status,
            stderr(&o)
        );
        o
    }

    /// Runs it and checks it ended with exit code `code`.
    pub fn exits(&self, code: i32) -> Output {
        let o = self.output();
        assert_eq!(
            o.status.code(),
            Some(code),
            "{}: {}",
            self.shown(),
            stderr(&o)
        );
        o
    }

    /// Runs it and checks it ended with exit code `code` and an error message containing
    /// `needle`.
    pub fn fails(&self, code: i32, needle: &str) -> Output {
        let o = self.exits(code);
        let e = stderr(&o);
        assert!(
            e.contains(needle),
            "{}: the message lacks `{needle}`:\n{e}",
            self.shown()
        );
        o
    }
}

/// The standard error of a run, as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The standard output of a run, as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}
