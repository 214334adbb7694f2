//! The project's one SVG renderer: a small dependency-free line plot (pure: returns the SVG
//! text). The figures (`cargo xtask figures`, through [`crate::figures::Table::svg`]) and the
//! command line's `--plot` outputs (`granbc_cli::report`) both draw through [`render`].

use std::fmt::Write as _;

/// What to draw from a table's columns.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    /// Column used as abscissa.
    pub x: usize,
    /// Columns drawn as lines, with their legend labels.
    pub ys: Vec<(usize, String)>,
    /// Axis labels.
    pub x_label: String,
    /// Axis labels.
    pub y_label: String,
}

const W: f64 = 720.0;
const H: f64 = 480.0;
const ML: f64 = 80.0;
const MR: f64 = 180.0;
const MT: f64 = 40.0;
const MB: f64 = 60.0;
const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| span / s <= 7.0)
        .unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut v = Vec::new();
    while t <= hi + 1e-9 * step && v.len() < 20 {
        v.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    v
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Renders the plot titled `title` of the table `rows` (one `Vec` a row, indexed by the
/// columns of `spec`); non-finite values are left out of their line.
pub fn render(title: &str, rows: &[Vec<f64>], spec: &PlotSpec) -> String {
    let xs: Vec<f64> = rows.iter().map(|r| r[spec.x]).collect();
    let (mut ylo, mut yhi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (c, _) in &spec.ys {
        for r in rows {
            if r[*c].is_finite() {
                ylo = ylo.min(r[*c]);
                yhi = yhi.max(r[*c]);
            }
        }
    }
    let (xlo, xhi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(*x), b.max(*x))
    });
    if ylo == yhi {
        ylo -= 1.0;
        yhi += 1.0;
    }
    let pad = 0.05 * (yhi - ylo);
    let (ylo, yhi) = (
        ylo.min(0.0_f64.max(ylo - pad)) - if ylo < 0.0 { pad } else { 0.0 },
        yhi + pad,
    );
    let px = |x: f64| ML + (x - xlo) / (xhi - xlo).max(f64::MIN_POSITIVE) * (W - ML - MR);
    let py = |y: f64| H - MB - (y - ylo) / (yhi - ylo) * (H - MT - MB);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="12" y="24" text-anchor="start" font-size="14">{}</text>"#,
        esc(title)
    );
    let _ = writeln!(
        s,
        r#"<rect x="{ML}" y="{MT}" width="{}" height="{}" fill="none" stroke="black"/>"#,
        W - ML - MR,
        H - MT - MB
    );
    for t in nice_ticks(xlo, xhi) {
        let x = px(t);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#ddd"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            MT,
            H - MB,
            H - MB + 18.0,
            fmt_tick(t)
        );
    }
    for t in nice_ticks(ylo, yhi) {
        let y = py(t);
        let _ = writeln!(
            s,
            r##"<line x1="{ML}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            W - MR,
            ML - 6.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        (ML + W - MR) / 2.0,
        H - 18.0,
        esc(&spec.x_label)
    );
    let _ = writeln!(
        s,
        r#"<text x="20" y="{}" text-anchor="middle" transform="rotate(-90 20 {})">{}</text>"#,
        (MT + H - MB) / 2.0,
        (MT + H - MB) / 2.0,
        esc(&spec.y_label)
    );
    for (n, (c, label)) in spec.ys.iter().enumerate() {
        let color = COLORS[n % COLORS.len()];
        let pts: Vec<String> = rows
            .iter()
            .filter(|r| r[*c].is_finite())
            .map(|r| format!("{:.2},{:.2}", px(r[spec.x]), py(r[*c])))
            .collect();
        let dash = if n >= COLORS.len() {
            r#" stroke-dasharray="6 3""#
        } else {
            ""
        };
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{color}" stroke-width="2"{dash} points="{}"/>"#,
            pts.join(" ")
        );
        let ly = MT + 20.0 + 20.0 * n as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{color}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            W - MR + 12.0,
            W - MR + 36.0,
            W - MR + 42.0,
            ly + 4.0,
            esc(label)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn fmt_tick(t: f64) -> String {
    let a = t.abs();
    if a != 0.0 && !(1e-3..1e4).contains(&a) {
        format!("{t:.1e}")
    } else {
        let s = format!("{t:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".to_string() } else { s.to_string() }
    }
}
