//! Every registered figure passes its physics check, matches its insta snapshot, and matches
//! the committed CSV that `cargo xtask figures` wrote (so stale figures fail `cargo test`).

use granbc::figures::registry;
use std::path::Path;

#[test]
fn every_figure_passes_its_check_and_matches_its_snapshot() {
    let figures = registry();
    assert!(!figures.is_empty(), "the registry is empty");
    for fig in figures {
        let table = fig.run().unwrap_or_else(|e| panic!("{e}"));
        insta::with_settings!({ snapshot_path => "snapshots", prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!(fig.id, table.snapshot_text());
        });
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
