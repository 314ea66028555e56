//! Names drawn on a diagram: mirrors `A, B, ..., Z, AA, AB, ...`, portals
//! by their ids in brackets (`[blue]`) and virtual eyes `E, E', E'', E''', E⁴, ...`.
//!
//! ```text
//! mirror index i -> bijective base 26: 0 A, 25 Z, 26 AA, 27 AB, 701 ZZ, 702 AAA
//! portal i       -> "[" id "]"; "[portals[i]]" for an index the scene lacks
//! eye depth n    -> "E" followed by n primes for n <= 3, else "E" and n in superscript digits
//!                   (n counts every surface of the path: reflections and passages)
//! path           -> the names in order: "AB", "A[blue]"; joined by "·" once a mirror
//!                   name has more than one letter ("A·AB")
//! ```

use speculum::plan::Surface;
use speculum_scene::Portal;

/// The name of mirror `index` (its position in the scene's `mirrors` array).
///
/// ```
/// use speculum_preview::mirror_label;
/// assert_eq!(mirror_label(0), "A");
/// assert_eq!(mirror_label(25), "Z");
/// assert_eq!(mirror_label(26), "AA");
/// assert_eq!(mirror_label(27), "AB");
/// assert_eq!(mirror_label(26 + 26 * 26), "AAA");
/// ```
pub fn mirror_label(index: usize) -> String {
    let mut letters = Vec::new();
    let mut n = index + 1; // bijective numeration: digits 1..=26
    while n > 0 {
        n -= 1;
        letters.push(b'A' + (n % 26) as u8);
        n /= 26;
    }
    letters.reverse();
    String::from_utf8(letters).unwrap_or_default()
}

/// The name of an eye `depth` reflections deep: `E` for the camera itself.
///
/// ```
/// use speculum_preview::eye_label;
/// assert_eq!(eye_label(0), "E");
/// assert_eq!(eye_label(2), "E''");
/// assert_eq!(eye_label(3), "E'''");
/// assert_eq!(eye_label(12), "E¹²");
/// ```
pub fn eye_label(depth: usize) -> String {
    const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    if depth <= 3 {
        format!("E{}", "'".repeat(depth))
    } else {
        let digits: String = depth
            .to_string()
            .bytes()
            .map(|b| SUPERSCRIPT[usize::from(b - b'0')])
            .collect();
        format!("E{digits}")
    }
}

/// The name of portal `index` of `portals` (the scene's): its id in
/// brackets, or `[portals[index]]` when there is no such portal.
///
/// ```
/// use speculum_preview::portal_label;
/// assert_eq!(portal_label(&[], 2), "[portals[2]]");
/// ```
pub fn portal_label(portals: &[Portal], index: usize) -> String {
    portals
        .get(index)
        .map_or_else(|| format!("[portals[{index}]]"), |p| format!("[{}]", p.id))
}

/// The mirror path as mirror names: `AB` while every name is one letter,
/// `A·AB` otherwise (so that the path stays readable).
pub fn path_label(path: &[usize]) -> String {
    join(path.iter().map(|&m| mirror_label(m)).collect())
}

/// A path of mirrors and portals: mirrors by their letters, portals by
/// [`portal_label`]; the same as [`path_label`] of the mirror indices for a
/// path without portals.
///
/// ```
/// use speculum::plan::Surface;
/// use speculum_preview::{path_label, surface_path_label};
/// let path = [Surface::Mirror(0), Surface::Mirror(1)];
/// assert_eq!(surface_path_label(&path, &[]), path_label(&[0, 1]));
/// assert_eq!(surface_path_label(&[Surface::Mirror(0), Surface::Portal(3)], &[]), "A[portals[3]]");
/// // A two-letter mirror name: every name joined by a dot.
/// assert_eq!(surface_path_label(&[Surface::Mirror(26), Surface::Portal(0)], &[]), "AA·[portals[0]]");
/// ```
pub fn surface_path_label(path: &[Surface], portals: &[Portal]) -> String {
    join(
        path.iter()
            .map(|s| match *s {
                Surface::Mirror(m) => mirror_label(m),
                Surface::Portal(p) => portal_label(portals, p),
            })
            .collect(),
    )
}

/// Names concatenated while every mirror name is one letter (a portal's
/// brackets delimit it), joined by `·` otherwise.
fn join(names: Vec<String>) -> String {
    let short = names.iter().all(|n| n.starts_with('[') || n.len() == 1);
    if short {
        names.concat()
    } else {
        names.join("·")
    }
}

/// A mirror's roughness as its label shows it: at most two decimals,
/// without trailing zeros (`0.2`, `0.05`, `1`).
///
/// ```
/// use speculum_preview::roughness_label;
/// assert_eq!(roughness_label(0.2), "0.2");
/// assert_eq!(roughness_label(0.05), "0.05");
/// assert_eq!(roughness_label(1.0), "1");
/// ```
pub fn roughness_label(roughness: f32) -> String {
    let s = format!("{roughness:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
