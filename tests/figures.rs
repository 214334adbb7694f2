//! Every registered figure, at [`Fidelity::Quick`], passes its physics check and matches its
//! insta snapshot; a figure whose quick table is its full table also matches the committed CSV
//! that `cargo xtask figures` wrote (so stale figures fail `cargo test`). The rule is in the
//! docs of `granbc::figures`.

use granbc::figures::{Fidelity, registry};
use std::path::Path;

#[test]
fn every_figure_passes_its_check_and_matches_its_snapshot() {
    let figures = registry();
    assert!(!figures.is_empty(), "the registry is empty");
    for fig in figures {
        let table = fig.run(Fidelity::Quick).unwrap_or_else(|e| panic!("{e}"));
        let name = fig.snapshot_name(Fidelity::Quick);
        insta::with_settings!({ snapshot_path => "snapshots", prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!(name.as_str(), table.snapshot_text());
        });
        if !fig.matches_committed(Fidelity::Quick) {
            // Only `cargo xtask figures --check` compares the full table with the committed one.
            continue;
        }
        let committed = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("figures")
            .join(fig.group)
            .join(format!("{}.csv", fig.id));
        let old = std::fs::read_to_string(&committed)
            .unwrap_or_else(|_| panic!("{} is missing: run `cargo xtask figures`", committed.display()));
        assert_eq!(
            old,
            table.csv(),
            "{} is stale: run `cargo xtask figures`",
            committed.display()
        );
    }
}
