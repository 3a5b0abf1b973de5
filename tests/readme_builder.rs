//! The README's Builder section works as written: every code line of its
//! `Cargo.toml`, `build.rs` and `src/lib.rs` snippets is in
//! `examples/user-crate` (which CI builds and tests, also alone as no_std),
//! in the same order. Comments may differ.

const README: &str = include_str!("../README.md");

/// The code lines of `text`: trimmed, comments and blank lines dropped.
fn code_lines(text: &str, comment: &str) -> Vec<String> {
    text.lines()
        .map(|l| {
            // A trailing comment, outside string literals in these snippets.
            let l = match l.find(&format!(" {comment} ")) {
                Some(i) if !l[..i].contains('"') || l[..i].matches('"').count() % 2 == 0 => &l[..i],
                _ => l,
            };
            l.trim().to_string()
        })
        .filter(|l| !l.is_empty() && !l.starts_with(comment))
        .collect()
}

/// The fenced blocks of the README's "Generating code for your robot"
/// section, with their first line (which names the file).
fn snippets() -> Vec<(String, String)> {
    let start = README.find("## Generating code for your robot").unwrap();
    let end = start + README[start..].find("The module's API").unwrap();
    let mut out = Vec::new();
    let mut rest = &README[start..end];
    while let Some(open) = rest.find("```") {
        let body_start = open + rest[open..].find('\n').unwrap() + 1;
        let close = body_start + rest[body_start..].find("```").unwrap();
        let body = &rest[body_start..close];
        let first = body.lines().next().unwrap_or("").trim().to_string();
        out.push((first, body.to_string()));
        rest = &rest[close + 3..];
    }
    out
}

#[test]
fn builder_snippets_are_the_example_crate() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/user-crate/");
    let mut checked = Vec::new();
    for (first, body) in snippets() {
        let (file, comment) = match first.as_str() {
            "# Cargo.toml" => ("Cargo.toml", "#"),
            "// build.rs" => ("build.rs", "//"),
            "// src/lib.rs" => ("src/lib.rs", "//"),
            _ => continue,
        };
        let example = std::fs::read_to_string(format!("{dir}{file}")).unwrap();
        let have = code_lines(&example, comment);
        let want = code_lines(&body, comment);
        assert!(want.len() >= 3, "{file}: {want:?}");
        // In order: each README line found after the previous one.
        let mut at = 0;
        for line in &want {
            match have[at..].iter().position(|h| h == line) {
                Some(i) => at += i + 1,
                None => panic!(
                    "README's {file} line {line:?} is not in examples/user-crate/{file} (in order)"
                ),
            }
        }
        checked.push(file);
    }
    assert_eq!(checked, ["Cargo.toml", "build.rs", "src/lib.rs"]);
}
