//! The workspace's verdict on an image against the tracer
//! (`Agreement::check`): the fraction within the tolerance and the floor on
//! how many pixels were compared.

use speculum_scene::compare::{MIN_COMPARED_FRACTION, REQUIRED_FRACTION, Reference, TOLERANCE};

/// A 10 x 10 grey reference whose first `edges` pixels are edges.
fn reference(edges: usize) -> Reference {
    Reference {
        width: 10,
        height: 10,
        rgb: vec![[100, 100, 100]; 100],
        edge: (0..100).map(|i| i < edges).collect(),
    }
}

#[test]
fn an_edge_mask_that_swallows_the_picture_fails() {
    assert_eq!(MIN_COMPARED_FRACTION, 0.25);
    // 76 edge pixels leave 24 of 100 compared: below a quarter, so even a
    // perfect image fails; 75 leave 25, which passes.
    let perfect = |r: &Reference| r.agreement(|_, _| [100, 100, 100], TOLERANCE);
    let swallowed = perfect(&reference(76));
    assert_eq!(
        (swallowed.compared, swallowed.pixels, swallowed.fraction),
        (24, 100, 1.0)
    );
    let why = swallowed.check().unwrap_err();
    assert!(why.contains("too few pixels compared"), "{why}");
    assert!(perfect(&reference(75)).check().is_ok());
}

#[test]
fn the_fraction_within_the_tolerance_decides() {
    assert_eq!((TOLERANCE, REQUIRED_FRACTION), (3, 0.995));
    // No edges: 100 pixels compared. One pixel 4 levels off is 99 % within
    // 3/255 (fails); the same pixel 3 levels off is 100 % (passes).
    let r = reference(0);
    let one_off = |d: u8| {
        r.agreement(
            |x, y| {
                if (x, y) == (4, 4) {
                    [100 + d, 100, 100]
                } else {
                    [100, 100, 100]
                }
            },
            TOLERANCE,
        )
    };
    let four = one_off(4);
    assert_eq!((four.fraction, four.worst), (0.99, 4));
    assert!(four.check().unwrap_err().contains("need 99.5 %"));
    assert!(one_off(3).check().is_ok());
}
