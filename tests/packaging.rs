//! What a dependent crate pulls in: the `symdyn` facade without its default
//! `cli` feature builds none of the command-line tool's crates, and the
//! generator (a build dependency of every user crate) links neither the
//! runtime nor the CLI's or the benchmarks' crates. Read from `cargo tree`
//! (offline: the lock file already names every package).

use std::path::Path;
use std::process::Command;

/// The package names in `cargo tree ARGS -e normal --prefix none`, or `None`
/// (with a message) when cargo cannot be run here.
fn normal_dependencies(args: &[&str]) -> Option<Vec<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = match Command::new(&cargo)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
        .arg("tree")
        .args(args)
        .args(["-e", "normal", "--prefix", "none", "--offline"])
        .output()
    {
        Ok(out) => out,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            eprintln!("skipped: `{cargo}` was not found, so the dependency tree cannot be read");
            return None;
        }
        Err(e) => panic!("`{cargo} tree` did not start: {e}"),
    };
    assert!(
        out.status.success(),
        "`cargo tree {}` failed:\n{}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    // Lines are `name vX.Y.Z (path)` and may end in `(*)` for a repeat.
    Some(
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|l| l.split_whitespace().next())
            .map(str::to_string)
            .collect(),
    )
}

/// Fails naming every package of `forbidden` found in `tree`.
fn assert_absent(what: &str, tree: &[String], forbidden: &[&str]) {
    let found: Vec<&str> = forbidden
        .iter()
        .copied()
        .filter(|f| tree.iter().any(|p| p == f))
        .collect();
    assert!(
        found.is_empty(),
        "{what} depends on {}; its tree:\n{}",
        found.join(", "),
        tree.join("\n")
    );
}

#[test]
fn the_library_without_default_features_has_none_of_the_cli_crates() {
    let Some(tree) = normal_dependencies(&["-p", "symdyn", "--no-default-features"]) else {
        return;
    };
    // The facade's own crates are there: the check reads a real tree.
    for needed in ["symdyn-runtime", "symdyn-generated", "symdyn-codegen"] {
        assert!(
            tree.iter().any(|p| p == needed),
            "no {needed} in:\n{}",
            tree.join("\n")
        );
    }
    assert_absent(
        "symdyn --no-default-features",
        &tree,
        &[
            "clap",
            "plotters",
            "gif",
            "png",
            "csv",
            "dejavu",
            "serde_json",
            "rayon",
        ],
    );
}

#[test]
fn the_default_features_are_the_cli() {
    let Some(tree) = normal_dependencies(&["-p", "symdyn"]) else {
        return;
    };
    // The opposite check, so that the one above cannot pass on a tree that
    // `cargo tree` printed without these crates for another reason.
    for cli in ["clap", "plotters", "csv"] {
        assert!(
            tree.iter().any(|p| p == cli),
            "no {cli} in:\n{}",
            tree.join("\n")
        );
    }
}

#[test]
fn the_generator_links_neither_the_runtime_nor_the_cli_or_benchmark_crates() {
    let Some(tree) = normal_dependencies(&["-p", "symdyn-codegen"]) else {
        return;
    };
    assert_absent(
        "symdyn-codegen",
        &tree,
        &["symdyn-runtime", "clap", "criterion"],
    );
}
