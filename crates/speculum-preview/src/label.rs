//! Names drawn on a diagram: mirrors `A, B, ..., Z, AA, AB, ...` and virtual
//! eyes `E, E', E'', E''', E⁴, ...`.
//!
//! ```text
//! mirror index i -> bijective base 26: 0 A, 25 Z, 26 AA, 27 AB, 701 ZZ, 702 AAA
//! eye depth n    -> "E" followed by n primes for n <= 3, else "E" and n in superscript digits
//! ```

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

/// The mirror path as mirror names: `AB` while every name is one letter,
/// `A·AB` otherwise (so that the path stays readable).
pub fn path_label(path: &[usize]) -> String {
    let names: Vec<String> = path.iter().map(|&m| mirror_label(m)).collect();
    if names.iter().all(|n| n.len() == 1) {
        names.concat()
    } else {
        names.join("·")
    }
}
