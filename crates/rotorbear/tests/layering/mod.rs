//! The layering of the source tree, read from the `use` lines: the library's top-level modules
//! may use only modules below them in the order written in `docs/architecture.md` (its
//! `layers` block), and no two files of one crate — in the library and in the CLI — import each
//! other in a cycle (a parent module and its own children excepted: a child uses what its
//! parent declares).
//!
//! What counts as a use: every `crate::a::b` path and every `super::…` path in code outside
//! comments, doc comments and `#[cfg(test)]` modules (a `tests.rs` file or a `tests/` folder is
//! test code too); a `use crate::{a, b::c}` group counts each of its items.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module path inside one crate, e.g. `["ensemble", "tangent", "store"]` (empty: the root).
type ModPath = Vec<String>;

/// Every non-test source file of the crate at `src`, keyed by its module path.
fn modules(src: &Path) -> BTreeMap<ModPath, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if path.is_dir() {
                if name != "tests" {
                    stack.push(path);
                }
                continue;
            }
            if !name.ends_with(".rs") || name == "tests.rs" || name.ends_with("_tests.rs") {
                continue;
            }
            let rel = path.strip_prefix(src).unwrap();
            let mut parts: ModPath = rel
                .iter()
                .map(|p| p.to_string_lossy().into_owned())
                .collect();
            let file = parts.pop().unwrap();
            let stem = file.trim_end_matches(".rs");
            if !matches!(stem, "mod" | "lib" | "main") {
                parts.push(stem.to_string());
            }
            out.insert(parts, std::fs::read_to_string(&path).unwrap());
        }
    }
    out
}

/// The code of a file without comments, string literals and `#[cfg(test)]` items.
fn code_lines(text: &str) -> String {
    let mut out = String::new();
    let mut skip_depth: Option<i64> = None;
    let mut depth = 0i64;
    let mut cfg_test = false;
    for line in text.lines() {
        let trimmed = line.trim_start();
        if trimmed.starts_with("//") {
            continue;
        }
        let code = strip_strings(line.split("//").next().unwrap_or(""));
        let opens = code.matches('{').count() as i64;
        let closes = code.matches('}').count() as i64;
        if skip_depth.is_none() && cfg_test && (opens > 0 || code.trim_end().ends_with(';')) {
            // the item after `#[cfg(test)]`: skip it to its closing brace
            cfg_test = false;
            if opens > closes {
                skip_depth = Some(depth);
            }
            depth += opens - closes;
            continue;
        }
        if trimmed.starts_with("#[cfg(test)]") || trimmed.starts_with("#[cfg(all(test") {
            cfg_test = true;
            continue;
        }
        depth += opens - closes;
        if let Some(d) = skip_depth {
            if depth <= d {
                skip_depth = None;
            }
            continue;
        }
        out.push_str(&code);
        out.push('\n');
    }
    out
}

/// `code` with the contents of its string and char literals blanked.
fn strip_strings(code: &str) -> String {
    let mut out = String::with_capacity(code.len());
    let mut in_str = false;
    let mut escaped = false;
    for c in code.chars() {
        if in_str {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_str = false;
                out.push('"');
            }
            continue;
        }
        if c == '"' {
            in_str = true;
        }
        out.push(c);
    }
    out
}

/// The module paths a file's code names, resolved to crate-absolute form (`super::` against
/// the file's own module `me`), each as long as it was written.
fn referenced_paths(me: &[String], code: &str) -> Vec<ModPath> {
    let mut out = Vec::new();
    let bytes: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < bytes.len() {
        let rest: String = bytes[i..bytes.len().min(i + 7)].iter().collect();
        let boundary = i == 0 || !(bytes[i - 1].is_alphanumeric() || bytes[i - 1] == '_');
        let base: Option<(ModPath, usize)> = if boundary && rest.starts_with("crate::") {
            Some((Vec::new(), 7))
        } else if boundary && rest.starts_with("super::") {
            // `super::super::x` climbs once per `super::`
            let mut up = me.to_vec();
            let mut j = i;
            loop {
                let s: String = bytes[j..bytes.len().min(j + 7)].iter().collect();
                if s != "super::" {
                    break;
                }
                up.pop();
                j += 7;
            }
            Some((up, j - i))
        } else {
            None
        };
        let Some((base, skip)) = base else {
            i += 1;
            continue;
        };
        i += skip;
        let (paths, used) = parse_tree(&bytes[i..]);
        out.extend(prefixed(&base, paths));
        i += used.max(1);
    }
    out
}

/// Each of `paths` behind `base`.
fn prefixed(base: &[String], paths: Vec<ModPath>) -> impl Iterator<Item = ModPath> + '_ {
    paths
        .into_iter()
        .map(move |p| base.iter().cloned().chain(p).collect())
}

/// Parses `a::b::{c, d::e}` (or `a::b`) at the start of `s`: the paths it names and how many
/// characters it took.
fn parse_tree(s: &[char]) -> (Vec<ModPath>, usize) {
    let mut i = 0;
    let mut prefix = Vec::new();
    loop {
        if i < s.len() && s[i] == '{' {
            i += 1;
            let mut paths = Vec::new();
            loop {
                while i < s.len() && (s[i].is_whitespace() || s[i] == ',') {
                    i += 1;
                }
                if i >= s.len() || s[i] == '}' {
                    i += 1;
                    break;
                }
                let (inner, used) = parse_tree(&s[i..]);
                paths.extend(prefixed(&prefix, inner));
                i += used.max(1);
                // skip ` as name` and anything else up to the next item
                while i < s.len() && s[i] != ',' && s[i] != '}' {
                    i += 1;
                }
            }
            return (paths, i);
        }
        let start = i;
        while i < s.len() && (s[i].is_alphanumeric() || s[i] == '_') {
            i += 1;
        }
        if i > start {
            prefix.push(s[start..i].iter().collect::<String>());
        }
        if i + 1 < s.len() && s[i] == ':' && s[i + 1] == ':' {
            i += 2;
            continue;
        }
        return (vec![prefix], i);
    }
}

/// The module of `modules` that `path` falls in: its longest prefix that is a file's module.
fn owner<'a>(modules: &'a BTreeSet<ModPath>, path: &[String]) -> Option<&'a ModPath> {
    (0..=path.len())
        .rev()
        .find_map(|n| modules.get(&path[..n].to_vec()))
}

/// Each file's uses of other files: (from, to) module pairs, to ≠ from.
fn edges(src: &Path) -> BTreeSet<(ModPath, ModPath)> {
    let files = modules(src);
    let names: BTreeSet<ModPath> = files.keys().cloned().collect();
    let mut out = BTreeSet::new();
    for (me, text) in &files {
        for path in referenced_paths(me, &code_lines(text)) {
            if let Some(to) = owner(&names, &path) {
                if to != me {
                    out.insert((me.clone(), to.clone()));
                }
            }
        }
    }
    out
}

/// The library's documented order: the lines of the `layers` block of `docs/architecture.md`,
/// bottom first; names on one line share a rank. A name written with a trailing `*` may itself
/// name modules above it (the crate's error type, whose variants carry other modules' fault
/// types); its rank is [`EXEMPT`].
fn documented_order(doc: &str) -> BTreeMap<String, usize> {
    let block = doc
        .split("```layers")
        .nth(1)
        .expect("docs/architecture.md has a ```layers block")
        .split("```")
        .next()
        .unwrap();
    let mut rank = BTreeMap::new();
    for (i, line) in block
        .lines()
        .map(|l| l.split('#').next().unwrap().trim())
        .filter(|l| !l.is_empty())
        .enumerate()
    {
        for name in line.split_whitespace() {
            let exempt = name.ends_with('*');
            let name = name.trim_end_matches('*').trim_end_matches('/').to_string();
            rank.insert(name, if exempt { EXEMPT } else { i });
        }
    }
    rank
}

/// The rank of a module exempt from the order as a user of others; it is below every module as
/// the one they use.
const EXEMPT: usize = usize::MAX;

/// Uses that go up or sideways in `rank` (each as "from -> to"), and top-level modules that
/// the order does not name.
fn layer_violations(
    edges: &BTreeSet<(ModPath, ModPath)>,
    rank: &BTreeMap<String, usize>,
) -> Vec<String> {
    let mut bad = BTreeSet::new();
    for (from, to) in edges {
        let (Some(f), Some(t)) = (from.first(), to.first()) else {
            continue; // the crate root declares the modules
        };
        if f == t {
            continue;
        }
        match (rank.get(f), rank.get(t)) {
            (Some(&EXEMPT), Some(_)) | (Some(_), Some(&EXEMPT)) => {}
            (Some(rf), Some(rt)) if rt < rf => {}
            (Some(_), Some(_)) => {
                bad.insert(format!("{} -> {}", from.join("::"), to.join("::")));
            }
            (None, _) => {
                bad.insert(format!("module `{f}` is not in the documented order"));
            }
            (_, None) => {
                bad.insert(format!("module `{t}` is not in the documented order"));
            }
        }
    }
    bad.into_iter().collect()
}

/// Cycles among files that are not each other's ancestors: each strongly connected set of
/// two or more files, by module path. The uses of the top-level modules in `exempt` (the
/// error type's, which name the fault types they wrap) are left out.
fn file_cycles(edges: &BTreeSet<(ModPath, ModPath)>, exempt: &[&str]) -> Vec<Vec<String>> {
    let kept: Vec<&(ModPath, ModPath)> = edges
        .iter()
        .filter(|(a, b)| !(a.starts_with(b) || b.starts_with(a)))
        .filter(|(a, _)| !a.first().is_some_and(|m| exempt.contains(&m.as_str())))
        .collect();
    let nodes: BTreeSet<&ModPath> = kept.iter().flat_map(|(a, b)| [a, b]).collect();
    let reach = |start: &ModPath| -> BTreeSet<ModPath> {
        let mut seen = BTreeSet::new();
        let mut todo = vec![start.clone()];
        while let Some(n) = todo.pop() {
            for (a, b) in &kept {
                if *a == n && seen.insert(b.clone()) {
                    todo.push(b.clone());
                }
            }
        }
        seen
    };
    let reach_of: BTreeMap<&ModPath, BTreeSet<ModPath>> =
        nodes.iter().map(|&n| (n, reach(n))).collect();
    let mut cycles = BTreeSet::new();
    for &n in &nodes {
        let mut scc: Vec<String> = nodes
            .iter()
            .filter(|&&m| m != n && reach_of[n].contains(m) && reach_of[m].contains(n))
            .map(|m| m.join("::"))
            .collect();
        if !scc.is_empty() {
            scc.push(n.join("::"));
            scc.sort();
            cycles.insert(scc);
        }
    }
    cycles.into_iter().collect()
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn the_library_uses_only_modules_below_it_in_the_documented_order() {
    let doc = std::fs::read_to_string(workspace().join("docs/architecture.md")).unwrap();
    let rank = documented_order(&doc);
    let src = workspace().join("crates/rotorbear/src");
    let top: BTreeSet<String> = modules(&src)
        .keys()
        .filter_map(|m| m.first().cloned())
        .collect();
    let undocumented: Vec<&String> = top.iter().filter(|m| !rank.contains_key(*m)).collect();
    assert!(
        undocumented.is_empty(),
        "not in docs/architecture.md's layers: {undocumented:?}"
    );
    let bad = layer_violations(&edges(&src), &rank);
    assert!(
        bad.is_empty(),
        "uses against the documented order:\n{}",
        bad.join("\n")
    );
}

#[test]
fn no_file_of_the_library_or_the_cli_is_in_an_import_cycle() {
    for krate in ["rotorbear", "rotorbear-cli", "rotorbear-plot"] {
        let exempt: &[&str] = if krate == "rotorbear" {
            &["error"]
        } else {
            &[]
        };
        let cycles = file_cycles(
            &edges(&workspace().join("crates").join(krate).join("src")),
            exempt,
        );
        assert!(cycles.is_empty(), "{krate}: import cycles {cycles:?}");
    }
}

/// The checker itself finds what it must: a back-import, a sibling cycle, a grouped use, a
/// `super::` path, and ignores comments, strings and test modules.
#[test]
fn the_layering_checker_catches_back_imports_and_cycles() {
    let dir = tempfile_dir();
    let write = |rel: &str, text: &str| {
        let p = dir.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    };
    write("lib.rs", "pub mod low;\npub mod high;\n");
    write("low/mod.rs", "pub mod a;\npub mod b;\n// crate::high::X in a comment\nconst S: &str = \"crate::high\";\n#[cfg(test)]\nmod tests {\n    use crate::high::Y;\n}\n");
    write("low/a.rs", "use super::b::Thing;\n");
    write("low/b.rs", "use crate::{high::Z, low::a::Other};\n");
    write("high.rs", "use crate::low::Thing;\n");
    let rank: BTreeMap<String, usize> = [("low".to_string(), 0), ("high".to_string(), 1)].into();
    let e = edges(&dir);
    assert!(e.contains(&(vec!["low".into(), "b".into()], vec!["high".into()])));
    assert!(
        !e.contains(&(vec!["low".into()], vec!["high".into()])),
        "comment, string or test module counted"
    );
    assert_eq!(
        layer_violations(&e, &rank),
        vec!["low::b -> high".to_string()]
    );
    assert_eq!(
        file_cycles(&e, &[]),
        vec![vec!["low::a".to_string(), "low::b".to_string()]]
    );
    std::fs::write(dir.join("low/b.rs"), "pub struct Other;\n").unwrap();
    let e = edges(&dir);
    assert!(layer_violations(&e, &rank).is_empty());
    assert!(file_cycles(&e, &[]).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

fn tempfile_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorbear-layering-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The longest non-test file may have this many lines (issue 30: a room a newcomer can hold in
/// mind).
const MAX_FILE_LINES: usize = 800;
/// The longest function may have this many lines.
const MAX_FUNCTION_LINES: usize = 150;

/// The functions of `code` longer than `limit` lines: (name, first line, lines). A function
/// runs from its `fn` line to the line that closes its body's brace.
fn long_functions(code: &str, limit: usize) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = code.lines().collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let t = line.trim_start();
        let is_fn = [
            "fn ",
            "pub fn ",
            "pub(crate) fn ",
            "pub(super) fn ",
            "const fn ",
            "unsafe fn ",
        ]
        .iter()
        .any(|p| t.starts_with(p))
            || t.starts_with("pub const fn ")
            || t.starts_with("pub unsafe fn ")
            || t.starts_with("pub(crate) unsafe fn ");
        if !is_fn {
            continue;
        }
        let name: String = t
            .split("fn ")
            .nth(1)
            .unwrap_or("")
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        // the body starts at the first `{` at or after the signature; a `;` first means no body
        let mut depth = 0i64;
        let mut opened = false;
        for (j, l) in lines.iter().enumerate().skip(i) {
            let l = strip_strings(l.split("//").next().unwrap_or(""));
            for c in l.chars() {
                match c {
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => depth -= 1,
                    ';' if !opened && depth == 0 => break,
                    _ => {}
                }
            }
            if !opened && l.trim_end().ends_with(';') {
                break;
            }
            if opened && depth <= 0 {
                let length = j - i + 1;
                if length > limit {
                    out.push((name.clone(), i + 1, length));
                }
                break;
            }
        }
    }
    out
}

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// No non-test source file of the workspace's crates is over 800 lines (a file's lines less its
/// `#[cfg(test)]` modules; `tests.rs`, `*_tests.rs` and `tests/` are test code), and no function
/// anywhere in their `src/` is over 150 lines.
#[test]
fn no_file_or_function_is_too_long() {
    let mut bad = Vec::new();
    for krate in [
        "rotorbear",
        "rotorbear-cli",
        "rotorbear-plot",
        "rotorbear-py",
    ] {
        let src = workspace().join("crates").join(krate).join("src");
        for path in rust_files(&src) {
            let text = std::fs::read_to_string(&path).unwrap();
            let rel = path
                .strip_prefix(workspace())
                .unwrap()
                .display()
                .to_string();
            let name = path.file_name().unwrap().to_string_lossy();
            let test_file = name == "tests.rs"
                || name.ends_with("_tests.rs")
                || path.components().any(|c| c.as_os_str() == "tests");
            if !test_file {
                let lines = without_test_modules(&text).lines().count();
                if lines > MAX_FILE_LINES {
                    bad.push(format!("{rel}: {lines} non-test lines"));
                }
            }
            for (f, at, n) in long_functions(&text, MAX_FUNCTION_LINES) {
                bad.push(format!("{rel}:{at}: fn {f} has {n} lines"));
            }
        }
    }
    assert!(bad.is_empty(), "over the limits:\n{}", bad.join("\n"));
}

/// `text` without its `#[cfg(test)]` items (every line kept otherwise, comments included).
fn without_test_modules(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        if line.trim_start().starts_with("#[cfg(test)]") {
            // skip the item: to the end of its braces, or its one line
            let mut depth = 0i64;
            let mut opened = false;
            for l in lines.by_ref() {
                let code = strip_strings(l.split("//").next().unwrap_or(""));
                depth += code.matches('{').count() as i64 - code.matches('}').count() as i64;
                opened |= code.contains('{');
                if (opened && depth <= 0) || (!opened && code.trim_end().ends_with(';')) {
                    break;
                }
            }
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// The length checker sees a long function, a short one, a declaration and a test module.
#[test]
fn the_length_checker_counts_functions_and_test_modules() {
    let long_body = "    let x = 1;\n".repeat(10);
    let code = format!(
        "fn short() {{\n    1\n}}\npub fn long() -> u8 {{\n{long_body}    0\n}}\nfn decl();\n#[cfg(test)]\nmod tests {{\n    fn t() {{}}\n}}\n"
    );
    assert_eq!(long_functions(&code, 5), vec![("long".to_string(), 4, 13)]);
    assert_eq!(without_test_modules(&code).lines().count(), 17);
}
