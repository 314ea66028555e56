//! Plots a frame's cost against the recursion depth from the figures the
//! renderer's bench writes (`portal_depth` group of
//! `crates/speculum-wgpu/benches/render.rs`, a CSV with the columns
//! `depth,passes,ideal_ratio,alternating_ratio,criterion_ms,criterion_ratio`):
//! the ratio to the depth-0 frame measured frame against frame (the median
//! of alternating pairs) beside the plan's ideal ratio and 1.3 x the ideal.
//! Criterion's medians, measured one depth after the other, are in the CSV
//! but not drawn: on a shared machine the load drifts between them
//! (docs/performance.md).
//!
//! ```text
//! cargo bench -p speculum-wgpu --bench render -- portal_depth
//! cargo run -p speculum-preview --example frame_cost_plot -- target/portal-depth.csv docs/images/portal-depth-cost.png
//! ```

use speculum_preview::{LinePlot, Series, write_png};

/// One row of the CSV.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Row {
    depth: f32,
    ideal: f32,
    alternating: f32,
}

/// The rows of the bench's CSV, columns found by their header names.
fn parse(text: &str) -> Result<Vec<Row>, String> {
    let mut lines = text.lines().enumerate();
    let header: Vec<&str> = lines
        .next()
        .ok_or("empty file")?
        .1
        .split(',')
        .map(str::trim)
        .collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("no column {name:?} in the header"))
    };
    let (d, i, a) = (
        column("depth")?,
        column("ideal_ratio")?,
        column("alternating_ratio")?,
    );
    let mut rows = Vec::new();
    for (n, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let number = |k: usize| -> Result<f32, String> {
            let field = fields.get(k).ok_or_else(|| {
                format!(
                    "line {}: needs {} fields, has {}",
                    n + 1,
                    header.len(),
                    fields.len()
                )
            })?;
            field
                .parse::<f32>()
                .map_err(|e| format!("line {}, field {}: {field:?}: {e}", n + 1, k + 1))
        };
        rows.push(Row {
            depth: number(d)?,
            ideal: number(i)?,
            alternating: number(a)?,
        });
    }
    if rows.is_empty() {
        return Err("no rows after the header".into());
    }
    Ok(rows)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(csv), Some(out)) = (args.next(), args.next()) else {
        eprintln!("usage: frame_cost_plot FIGURES.csv OUT.png");
        std::process::exit(2);
    };
    let rows = match std::fs::read_to_string(&csv)
        .map_err(|e| e.to_string())
        .and_then(|t| parse(&t))
    {
        Ok(rows) => rows,
        Err(e) => {
            eprintln!("error: {csv}: {e}");
            std::process::exit(1);
        }
    };
    let max_depth = rows.iter().map(|r| r.depth).fold(1.0, f32::max);
    let top = rows
        .iter()
        .map(|r| r.alternating.max(1.3 * r.ideal))
        .fold(1.0, f32::max);
    let y_max = (top * 5.0).ceil() / 5.0 + 0.2;
    let series = |label: &str, rgba: [u8; 4], f: &dyn Fn(&Row) -> f32| Series {
        label: label.into(),
        rgba,
        points: rows.iter().map(|r| (r.depth, f(r))).collect(),
    };
    let plot = LinePlot {
        title: "Portal tunnel, 1280 x 720: frame time against recursion depth".into(),
        x_axis: ("max_bounces (passages)".into(), (0.0, max_depth), 2.0),
        y_axis: ("frame time / frame at depth 0".into(), (0.8, y_max), 0.1),
        series: vec![
            series(
                "measured: median of alternating frame pairs",
                [200, 60, 30, 255],
                &|r| r.alternating,
            ),
            series(
                "ideal: 1 + pass pixels / image pixels",
                [30, 110, 200, 255],
                &|r| r.ideal,
            ),
            series("1.3 x ideal", [150, 150, 150, 255], &|r| 1.3 * r.ideal),
        ],
    };
    let page = match plot.draw(720, 440) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    if let Err(e) = write_png(&page, &out) {
        eprintln!("error: cannot write {out}: {e}");
        std::process::exit(1);
    }
}

#[cfg(test)]
mod tests {
    use super::parse;

    #[test]
    fn rows_are_read_by_their_column_names_and_bad_fields_named() {
        let rows = parse(
            "depth,passes,ideal_ratio,alternating_ratio,criterion_ms,criterion_ratio\n\
             0,1,1.0,1.0,10.0,1.0\n4,5,1.14,1.2,,\n",
        )
        .unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(
            (rows[1].depth, rows[1].ideal, rows[1].alternating),
            (4.0, 1.14, 1.2)
        );
        let e = parse("depth,ideal_ratio,alternating_ratio\n1,x,3\n").unwrap_err();
        assert!(e.contains("line 2, field 2"), "{e}");
        assert!(
            parse("depth,ideal_ratio\n")
                .unwrap_err()
                .contains("alternating_ratio")
        );
        assert!(
            parse("depth,ideal_ratio,alternating_ratio\n")
                .unwrap_err()
                .contains("no rows")
        );
    }
}
