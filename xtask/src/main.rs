//! Project automation: `cargo xtask figures [--check] [--only ID]` regenerates (or checks) every
//! figure of the registry in `granbc::figures`, at full fidelity; `cargo xtask verify` runs the full verification
//! grids of the transfer rates against their defining integrals; `cargo xtask workprec [--quick]`
//! regenerates the work-precision tables of the Chapter 4 solves in
//! `docs/performance-workprec.md`.

mod verify;
mod workprec;

use anyhow::{Context, Result, bail};
use granbc::figures::{Fidelity, Table, registry};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("figures") => figures(&args[1..]),
        Some("verify") => verify::run(&root(), &args[1..]),
        Some("workprec") => workprec::run(&root(), &args[1..]),
        _ => {
            eprintln!(
                "usage: cargo xtask figures [--check] [--only ID] | cargo xtask verify [--quick] | cargo xtask workprec [--quick]"
            );
            bail!("unknown or missing command")
        }
    }
}

fn json(table: &Table, caption: &str) -> serde_json::Value {
    use serde_json::{Map, Value, json};
    let params: Map<String, Value> = table
        .parameters
        .iter()
        .map(|(k, v)| ((*k).to_string(), Value::String(v.clone())))
        .collect();
    let rows: Vec<Vec<Value>> = table
        .rows
        .iter()
        .map(|r| {
            r.iter()
                .map(|x| {
                    let s = granbc::figures::format_sig(*x, table.significant_digits, table.zero_floor);
                    s.parse::<f64>().map(Value::from).unwrap_or(Value::Null)
                })
                .collect()
        })
        .collect();
    json!({
        "id": table.id,
        "title": table.title,
        "caption": caption,
        "equations": table.equations,
        "parameters": params,
        "significant_digits": table.significant_digits,
        "zero_floor": table.zero_floor,
        "columns": table.columns,
        "rows": rows,
        "generated_by": "cargo xtask figures",
    })
}

fn figures(args: &[String]) -> Result<()> {
    let check = args.iter().any(|a| a == "--check");
    let only = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|i| args.get(i + 1));
    let out = root().join("figures");
    let mut failures = Vec::new();
    let mut index: Vec<(String, String, String, bool)> = Vec::new();
    for fig in registry() {
        if only.is_some_and(|o| o != fig.id) {
            continue;
        }
        let t0 = std::time::Instant::now();
        let table = fig
            .run(Fidelity::Full)
            .with_context(|| format!("figure {}", fig.id))?;
        let dir = out.join(fig.group);
        let csv_path = dir.join(format!("{}.csv", fig.id));
        let csv = table.csv();
        let has_plot = table.plot.is_some();
        if check {
            let old = std::fs::read_to_string(&csv_path).unwrap_or_default();
            if old != csv {
                let diff = first_difference(&old, &csv);
                failures.push(format!(
                    "{}: {} differs from the regenerated table ({diff})",
                    fig.id,
                    csv_path.display()
                ));
            }
        } else {
            std::fs::create_dir_all(&dir)?;
            std::fs::write(&csv_path, &csv)?;
            let j = serde_json::to_string_pretty(&json(&table, fig.caption))?;
            std::fs::write(dir.join(format!("{}.json", fig.id)), j + "\n")?;
            if let Some(svg) = table.svg() {
                std::fs::write(dir.join(format!("{}.svg", fig.id)), svg)?;
            }
        }
        index.push((
            fig.group.to_string(),
            fig.id.to_string(),
            fig.caption.to_string(),
            has_plot,
        ));
        println!(
            "{:<32} {:>4} rows  {:>8.1} ms  check ok",
            fig.id,
            table.rows.len(),
            t0.elapsed().as_secs_f64() * 1e3
        );
    }
    if !check && only.is_none() {
        std::fs::write(out.join("index.md"), index_page(&index))?;
    }
    if !failures.is_empty() {
        for f in &failures {
            eprintln!("{f}");
        }
        bail!(
            "{} figure(s) differ; run `cargo xtask figures` and review the diff",
            failures.len()
        );
    }
    Ok(())
}

fn first_difference(old: &str, new: &str) -> String {
    if old.is_empty() {
        return "no committed file".to_string();
    }
    for (i, (a, b)) in old.lines().zip(new.lines()).enumerate() {
        if a != b {
            return format!("line {}: committed `{a}`, regenerated `{b}`", i + 1);
        }
    }
    format!(
        "{} committed lines vs {} regenerated",
        old.lines().count(),
        new.lines().count()
    )
}

fn index_page(items: &[(String, String, String, bool)]) -> String {
    let mut s = String::from(
        "# Figures\n\nRegenerated by `cargo xtask figures`; checked by `cargo xtask figures --check` and \
         `cargo test`. Each plot sits beside the dissertation's caption (and what we plot, where it differs).\n\n",
    );
    let mut group = "";
    for (g, id, caption, has_plot) in items {
        if g != group {
            group = g;
            s.push_str(&format!("## {g}\n\n| plot | caption | data |\n|---|---|---|\n"));
        }
        let plot = if *has_plot {
            format!("![{id}]({g}/{id}.svg)")
        } else {
            "(table)".to_string()
        };
        let caption = caption.replace('|', "\\|").replace('\n', " ");
        s.push_str(&format!(
            "| {plot} | **{id}** {caption} | [csv]({g}/{id}.csv), [json]({g}/{id}.json) |\n"
        ));
    }
    s
}
