//! The repository's shape, read from its Rust sources as text:
//!
//! - [`long_files`]: source files of more than [`MAX_LINES`] lines;
//! - [`long_functions`]: functions that say `#[expect(clippy::too_many_lines)]` (clippy holds
//!   every other function to 100 lines, `clippy.toml`), counted per file;
//! - [`forbidden_allows`]: `allow`s of `clippy::too_many_lines` or
//!   `clippy::too_many_arguments`, which nothing may say;
//! - [`sibling_cycles`]: modules of a crate that import each other in a circle — sibling
//!   modules (children of one parent) whose code names items of one another through
//!   `crate::…`, `super::…` or `self::…` paths, directly or around a longer loop. A child
//!   naming its parent is not a cycle (that is how Rust modules share a parent's items).
//!
//! The test `tests/structure.rs` holds the repository to both, with a ratchet
//! (`tools/structure/allowed.txt`): the files and cycles listed there may stay until the
//! architecture work removes them, may shrink, and may not grow; nothing new may join them.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The most lines a source file may have.
pub const MAX_LINES: usize = 600;

/// What the repository at `root` breaks of the rules, one line each: `lines PATH N` for a
/// file of N lines over [`MAX_LINES`], `cycle CRATE A B …` for sibling modules of a crate
/// that import each other in a circle (in `allowed.txt`'s format).
pub fn findings(root: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut files = Vec::new();
    for dir in ["crates", "tools", "examples", "fuzz"] {
        files.extend(rust_files(&root.join(dir)));
    }
    let shown = |file: &Path| {
        file.strip_prefix(root)
            .unwrap_or(file)
            .display()
            .to_string()
    };
    for (file, lines) in long_files(&files) {
        out.push(format!("lines {} {lines}", shown(&file)));
    }
    for (file, count) in long_functions(&files) {
        out.push(format!("long-functions {} {count}", shown(&file)));
    }
    for (file, line) in forbidden_allows(&files) {
        out.push(format!("forbidden-allow {}:{line}", shown(&file)));
    }
    let sources: BTreeSet<PathBuf> = rust_files(&root.join("crates"))
        .iter()
        .filter_map(|f| f.parent())
        .filter(|d| d.ends_with("src"))
        .map(Path::to_path_buf)
        .collect();
    for src in sources {
        let krate = src.parent().and_then(|p| p.file_name()).unwrap_or_default();
        for cycle in sibling_cycles(&src) {
            out.push(format!(
                "cycle {} {}",
                krate.to_string_lossy(),
                cycle.join(" ")
            ));
        }
    }
    out
}

/// Every `.rs` file below `dir`, sorted, `target` folders skipped.
pub fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "target") {
                    stack.push(path);
                }
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The files of `files` longer than [`MAX_LINES`], with their line counts.
pub fn long_files(files: &[PathBuf]) -> Vec<(PathBuf, usize)> {
    files
        .iter()
        .filter_map(|f| {
            let lines = std::fs::read_to_string(f).ok()?.lines().count();
            (lines > MAX_LINES).then(|| (f.clone(), lines))
        })
        .collect()
}

/// The attribute that lets one function be longer than clippy's limit: an expectation, so
/// that it fails once the function is short enough (`#[expect(` then, perhaps on the next
/// line, this lint).
const LONG_FUNCTION: (&str, &str) = ("#[expect(", "clippy::too_many_lines");

/// The files of `files` with functions that expect `clippy::too_many_lines`, with how many.
pub fn long_functions(files: &[PathBuf]) -> Vec<(PathBuf, usize)> {
    files
        .iter()
        .filter_map(|f| {
            let text = std::fs::read_to_string(f).ok()?;
            let count = text
                .match_indices(LONG_FUNCTION.0)
                .filter(|(i, m)| {
                    // An attribute (only whitespace before it on its line), not a mention.
                    let line_start = text[..*i].rfind('\n').map_or(0, |n| n + 1);
                    text[line_start..*i].trim().is_empty()
                        && text[i + m.len()..]
                            .trim_start()
                            .starts_with(LONG_FUNCTION.1)
                })
                .count();
            (count > 0).then(|| (f.clone(), count))
        })
        .collect()
}

/// The lints no code may `allow`: a long function or argument list is split instead.
const FORBIDDEN_ALLOWS: [&str; 2] = [
    "allow(clippy::too_many_lines",
    "allow(clippy::too_many_arguments",
];

/// Where `files` allow a lint of [`FORBIDDEN_ALLOWS`]: (file, line number).
pub fn forbidden_allows(files: &[PathBuf]) -> Vec<(PathBuf, usize)> {
    let mut out = Vec::new();
    for f in files {
        let Ok(text) = std::fs::read_to_string(f) else {
            continue;
        };
        for (i, line) in text.lines().enumerate() {
            let code = line.trim_start();
            if code.starts_with("#") && FORBIDDEN_ALLOWS.iter().any(|a| code.contains(a)) {
                out.push((f.clone(), i + 1));
            }
        }
    }
    out
}

/// The module path of a source file of a crate whose sources are in `src`: `lib.rs` and
/// `main.rs` are the root (`[]`), `a/mod.rs` and `a.rs` are `[a]`, `a/b.rs` is `[a, b]`.
pub fn module_path(src: &Path, file: &Path) -> Option<Vec<String>> {
    let relative = file.strip_prefix(src).ok()?;
    let mut parts: Vec<String> = relative
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let last = parts.pop()?;
    let stem = last.strip_suffix(".rs")?;
    if !(parts.is_empty() && (stem == "lib" || stem == "main") || stem == "mod") {
        parts.push(stem.to_owned());
    }
    Some(parts)
}

/// The module paths named in `source` (of module `module`) by `crate::`, `super::` and
/// `self::` paths, resolved to absolute paths (as far as the path goes: the last segments
/// may be items rather than modules).
pub fn named_paths(module: &[String], source: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for line in source.lines() {
        let code = line.split("//").next().unwrap_or("");
        for (at, _) in code.match_indices("::") {
            let head_start = code[..at]
                .rfind(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .map_or(0, |i| i + 1);
            let path = &code[head_start..];
            // Only the start of a path: `crate::a::b` is seen once, at its first `::`.
            if head_start + path.find("::").unwrap_or(0) != at {
                continue;
            }
            let segments: Vec<&str> = path
                .split("::")
                .map(|s| {
                    s.split(|c: char| !(c.is_alphanumeric() || c == '_'))
                        .next()
                        .unwrap_or("")
                })
                .take_while(|s| !s.is_empty())
                .collect();
            if let Some(resolved) = resolve(module, &segments) {
                out.push(resolved);
            }
        }
    }
    out
}

/// The absolute path of `segments` written in `module` (`super` is the module's parent,
/// whether its file is `a.rs` or `a/mod.rs`).
fn resolve(module: &[String], segments: &[&str]) -> Option<Vec<String>> {
    let (first, rest) = segments.split_first()?;
    let mut base: Vec<String> = match *first {
        "crate" => Vec::new(),
        "self" => module.to_vec(),
        "super" => {
            let mut m = module.to_vec();
            m.pop()?;
            let mut rest = rest;
            while rest.first() == Some(&"super") {
                m.pop()?;
                rest = &rest[1..];
            }
            m.extend(rest.iter().map(|s| s.to_string()));
            return Some(m);
        }
        _ => return None,
    };
    base.extend(rest.iter().map(|s| s.to_string()));
    Some(base)
}

/// The cycles between sibling modules of the crate whose sources are in `src`, each as the
/// sorted module paths (`a::b`) of one strongly connected group.
pub fn sibling_cycles(src: &Path) -> Vec<Vec<String>> {
    let files = rust_files(src);
    let modules: BTreeSet<Vec<String>> = files.iter().filter_map(|f| module_path(src, f)).collect();
    // Edges between siblings: from the child of a common parent that holds the naming
    // module to the child that holds the named one.
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for file in &files {
        let Some(from) = module_path(src, file) else {
            continue;
        };
        let Ok(source) = std::fs::read_to_string(file) else {
            continue;
        };
        for named in named_paths(&from, &source) {
            // The longest prefix that is a module of the crate.
            let Some(to) = (0..=named.len())
                .rev()
                .map(|n| named[..n].to_vec())
                .find(|p| modules.contains(p))
            else {
                continue;
            };
            let common = from.iter().zip(&to).take_while(|(a, b)| a == b).count();
            if common < from.len() && common < to.len() {
                let a = from[..=common].to_vec();
                let b = to[..=common].to_vec();
                edges.entry(a).or_default().insert(b);
            }
        }
    }
    strongly_connected(&edges)
        .into_iter()
        .filter(|group| group.len() > 1)
        .map(|group| group.into_iter().map(|m| m.join("::")).collect())
        .collect()
}

/// Tarjan's strongly connected components of a directed graph.
fn strongly_connected(
    edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
) -> Vec<BTreeSet<Vec<String>>> {
    struct State<'a> {
        edges: &'a BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        index: BTreeMap<&'a Vec<String>, usize>,
        low: BTreeMap<&'a Vec<String>, usize>,
        stack: Vec<&'a Vec<String>>,
        on_stack: BTreeSet<&'a Vec<String>>,
        groups: Vec<BTreeSet<Vec<String>>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a Vec<String>) {
        let i = s.index.len();
        s.index.insert(v, i);
        s.low.insert(v, i);
        s.stack.push(v);
        s.on_stack.insert(v);
        for w in s.edges.get(v).into_iter().flatten() {
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).expect("visited");
                *lv = (*lv).min(lw);
            } else if s.on_stack.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).expect("visited");
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut group = BTreeSet::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                group.insert(w.clone());
                if w == v {
                    break;
                }
            }
            s.groups.push(group);
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        groups: Vec::new(),
    };
    let nodes: BTreeSet<&Vec<String>> = edges
        .iter()
        .flat_map(|(k, vs)| std::iter::once(k).chain(vs))
        .collect();
    for v in nodes {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.groups
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(path: &str) -> Vec<String> {
        path.split("::")
            .filter(|s| !s.is_empty())
            .map(str::to_owned)
            .collect()
    }

    #[test]
    fn files_map_to_module_paths() {
        let src = Path::new("src");
        assert_eq!(module_path(src, Path::new("src/lib.rs")), Some(m("")));
        assert_eq!(module_path(src, Path::new("src/a.rs")), Some(m("a")));
        assert_eq!(module_path(src, Path::new("src/a/mod.rs")), Some(m("a")));
        assert_eq!(module_path(src, Path::new("src/a/b.rs")), Some(m("a::b")));
    }

    #[test]
    fn crate_super_and_self_paths_resolve_and_other_paths_do_not() {
        let source = "use crate::a::B;\nuse super::c::{D, E};\nlet x = self::f::g();\n\
                      use std::fmt; // crate::not_this\nuse super::super::h;";
        let named = named_paths(&m("p::q"), source);
        assert_eq!(
            named,
            vec![m("a::B"), m("p::c"), m("p::q::f::g"), m("h")],
            "{named:?}"
        );
    }

    #[test]
    fn a_cycle_between_siblings_is_found_and_a_child_using_its_parent_is_not() {
        let dir = std::env::temp_dir().join(format!("structure-check-{}", std::process::id()));
        let src = dir.join("src");
        std::fs::create_dir_all(src.join("p")).unwrap();
        let write = |f: &str, s: &str| std::fs::write(src.join(f), s).unwrap();
        write("lib.rs", "mod p;\nmod z;\n");
        write("p/mod.rs", "mod a;\nmod b;\nmod c;\npub struct Shared;\n");
        write("p/a.rs", "use super::b::B;\nuse super::Shared;\n");
        write("p/b.rs", "pub struct B;\nuse crate::p::c::C;\n");
        write("p/c.rs", "pub struct C;\nfn f() { super::a::g(); }\n");
        write("z.rs", "use crate::p::Shared;\n");
        let cycles = sibling_cycles(&src);
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(cycles, vec![vec!["p::a", "p::b", "p::c"]]);
    }
}
