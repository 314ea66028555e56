//! An image against the reference tracer: the workspace's one comparison
//! ([`speculum_scene::compare`]: edges from the tracer alone, 3/255 on
//! 99.5 % of the other pixels, which must be at least a quarter of the
//! image), its figures printed, its images written on failure.

use speculum_scene::Rgba8Image;
use speculum_scene::compare::{Agreement, Reference, TOLERANCE};

use crate::paths::output_dir;

/// Compares `image` with `reference` and prints `NAME: <summary>`.
///
/// # Panics
///
/// When the sizes differ, or [`Agreement::check`] fails; then
/// `NAME-actual.png`, `NAME-expected.png` and `NAME-difference.png` are
/// written to [`output_dir`] first.
pub fn check_against(name: &str, reference: &Reference, image: &Rgba8Image) -> Agreement {
    assert_eq!(
        (image.width(), image.height()),
        (reference.width, reference.height),
        "{name}: the image's size is not the reference's"
    );
    let agreement = reference.agreement(|x, y| image.rgb_at(x, y), TOLERANCE);
    eprintln!("{name}: {}", agreement.summary());
    if let Err(why) = agreement.check() {
        save_comparison(name, reference, image);
        panic!("{name}: {why}");
    }
    agreement
}

/// Writes `NAME-actual.png`, `NAME-expected.png` and `NAME-difference.png`
/// (|difference| x 8, edge pixels dark blue) to [`output_dir`].
pub fn save_comparison(name: &str, reference: &Reference, image: &Rgba8Image) {
    let Some(dir) = output_dir() else {
        return;
    };
    let (w, h) = (reference.width, reference.height);
    let expected: Vec<u8> = reference.rgb.iter().flatten().copied().collect();
    let difference: Vec<u8> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .flat_map(|(x, y)| {
            let i = (y * w + x) as usize;
            if reference.edge[i] {
                return [0, 0, 60];
            }
            let got = image.rgb_at(x, y);
            let want = reference.rgb[i];
            [0, 1, 2].map(|c| (u32::from(got[c].abs_diff(want[c])) * 8).min(255) as u8)
        })
        .collect();
    let images = [
        ("actual", image.to_rgb()),
        ("expected", expected),
        ("difference", difference),
    ];
    for (suffix, rgb) in images {
        let path = dir.join(format!("{name}-{suffix}.png"));
        match speculum_scene::write_rgb8_png(&path, w, h, &rgb) {
            Ok(()) => eprintln!("wrote {}", path.display()),
            Err(e) => eprintln!("{e}"),
        }
    }
}
