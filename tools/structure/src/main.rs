//! `cargo run -p structure-check`: prints the repository's source files over the line limit
//! and the import cycles between sibling modules of each crate, in the format of
//! `tools/structure/allowed.txt` (what `tests/structure.rs` checks the findings against).

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for finding in structure_check::findings(&root) {
        println!("{finding}");
    }
}
