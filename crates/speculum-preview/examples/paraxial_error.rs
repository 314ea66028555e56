//! Plots the relative depth error of the paraxial refraction approximation
//! (`speculum::paraxial_refraction_matrix`: depth scaled by n1 / n2) against
//! the exact virtual vertex, over the eye-side angle of incidence:
//!
//! ```text
//! cargo run -p speculum-preview --example paraxial_error -- docs/images/paraxial-error.png
//! ```

use speculum_preview::{LinePlot, Series, write_png};

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "paraxial-error.png".into());
    let curve = |n2: f32| -> Vec<(f32, f32)> {
        (0..=160)
            .filter_map(|i| {
                let deg = i as f32 * 0.5;
                let e = speculum::paraxial_depth_error(1.0, n2, deg.to_radians())?;
                Some((deg, 100.0 * e))
            })
            .collect()
    };
    let plot = LinePlot {
        title: "Paraxial refraction: relative depth error against the exact solution".into(),
        x_axis: (
            "eye-side angle of incidence (degrees)".into(),
            (0.0, 80.0),
            10.0,
        ),
        y_axis: ("error (%)".into(), (0.0, 100.0), 10.0),
        series: vec![
            Series {
                label: "water, n = 1.333 (7.0 % at 30 deg, 19.9 % at 45 deg)".into(),
                rgba: [30, 110, 200, 255],
                points: curve(1.333),
            },
            Series {
                label: "glass, n = 1.5".into(),
                rgba: [200, 80, 30, 255],
                points: curve(1.5),
            },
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
