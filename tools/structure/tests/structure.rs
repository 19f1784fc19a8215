//! The repository keeps its shape: no source file over 600 lines, no function over clippy's
//! 100 lines (those that still are say `#[expect(clippy::too_many_lines)]`, counted per file),
//! no `allow` of `too_many_lines` or `too_many_arguments`, and no import cycle between
//! sibling modules, but for what `tools/structure/allowed.txt` still lists — and those may
//! only shrink (a listed entry that improved must be lowered or deleted there, so the list
//! stays a ratchet).

use std::path::Path;

#[test]
fn no_file_grows_past_600_lines_and_no_sibling_modules_import_each_other_in_a_circle() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let allowed_text =
        std::fs::read_to_string(root.join("tools/structure/allowed.txt")).expect("allowed.txt");
    let allowed: Vec<&str> = allowed_text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .collect();
    let findings = structure_check::findings(&root);
    let mut problems = Vec::new();
    for finding in &findings {
        if !allowed.iter().any(|a| covers(a, finding)) {
            problems.push(format!("new or grown: {finding}"));
        }
    }
    for entry in &allowed {
        if !findings.iter().any(|f| f == entry) {
            let now = findings.iter().find(|f| covers(entry, f));
            problems.push(match now {
                Some(f) => format!("improved: {entry} is now {f} (update allowed.txt)"),
                None => format!("gone: {entry} (delete it from allowed.txt)"),
            });
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Whether allowed entry `allowed` permits `finding`: the same file at no more lines, or a
/// cycle among (some of) the same modules.
fn covers(allowed: &str, finding: &str) -> bool {
    let (a, f): (Vec<&str>, Vec<&str>) = (
        allowed.split_whitespace().collect(),
        finding.split_whitespace().collect(),
    );
    match (a.as_slice(), f.as_slice()) {
        (["lines", path, max], ["lines", file, n])
        | (["long-functions", path, max], ["long-functions", file, n]) => {
            path == file && n.parse::<usize>().ok() <= max.parse::<usize>().ok()
        }
        (["cycle", krate, modules @ ..], ["cycle", k, found @ ..]) => {
            krate == k && found.iter().all(|m| modules.contains(m))
        }
        _ => false,
    }
}

#[test]
fn an_entry_covers_the_same_file_at_fewer_lines_and_a_smaller_cycle() {
    assert!(covers("lines a.rs 700", "lines a.rs 650"));
    assert!(!covers("lines a.rs 700", "lines a.rs 701"));
    assert!(!covers("lines a.rs 700", "lines b.rs 650"));
    assert!(covers("long-functions a.rs 3", "long-functions a.rs 2"));
    assert!(!covers("long-functions a.rs 3", "long-functions a.rs 4"));
    assert!(!covers("lines a.rs 3", "long-functions a.rs 2"));
    assert!(!covers("forbidden-allow a.rs:3", "forbidden-allow a.rs:3"));
    assert!(covers("cycle g a b c", "cycle g a c"));
    assert!(!covers("cycle g a b", "cycle g a d"));
    assert!(!covers("cycle g a b", "cycle h a b"));
}
