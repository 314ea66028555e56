//! The bytes of a glTF 2.0 model, read within the [limits](crate::limits):
//! the `.gltf` JSON or the `.glb` container, and the buffers its meshes use.
//!
//! ```text
//! model file   .gltf (JSON) or .glb, opened by Limits::open as a mesh file
//! .glb         "glTF", version 2, length = the file's size; a JSON chunk,
//!              then an optional BIN chunk (buffer 0 without a uri); other
//!              chunks are skipped
//! buffer uri   "data:[<type>];base64,<data>"      decoded in memory
//!              a relative reference ("parts/body.bin", percent-encoded),
//!              resolved against the model's folder and opened by Limits::open
//!              anything else (a scheme such as http: or file:, an absolute
//!              path) is refused: nothing is downloaded
//! JSON         each `{` costs Limits::GLTF_OBJECT_BYTES of decoded_bytes,
//!              checked before the JSON is parsed
//! bytes        model file size + the byteLength of every buffer file read
//!              <= mesh_file_bytes, checked before a buffer is opened; a
//!              buffer must hold its byteLength, and no more is read
//! ```
//!
//! The JSON is parsed and validated by the `gltf` crate (references between
//! its objects, enumerations); what the meshes do with the bytes is checked
//! in [`crate::gltf_mesh`]. Images are never loaded.

use std::io::Read;
use std::path::{Path, PathBuf};

use crate::limits::{Budget, Exceeded, FileError, FileKind, Found, Limit, Limits};
use crate::mesh::MeshError;

/// A parsed and validated glTF document and where its buffers' bytes are.
pub(crate) struct GltfFile {
    /// The file, for messages.
    pub file: PathBuf,
    /// The document, validated by the `gltf` crate.
    pub document: gltf::Document,
    /// The bytes of the model file (for a `.glb`, the BIN chunk lies in it).
    bytes: Vec<u8>,
    /// The BIN chunk of a `.glb`, as a range of `bytes`.
    bin: Option<std::ops::Range<usize>>,
}

impl GltfFile {
    /// Reads and parses `file` (a `.gltf` or `.glb`) within `budget`'s limits.
    pub(crate) fn read(file: &Path, budget: &Budget) -> Result<GltfFile, MeshError> {
        let bytes = budget
            .limits
            .read(file, FileKind::Mesh)
            .map_err(|e| MeshError::opening(file, e))?;
        let invalid = |m: String| MeshError::Invalid(format!("{}: {m}", file.display()));
        let (json, bin) = if bytes.starts_with(b"glTF") {
            let (json, bin) = split_glb(&bytes).map_err(invalid)?;
            (json, bin)
        } else {
            (0..bytes.len(), None)
        };
        let parse_error = |m: String| {
            MeshError::Invalid(format!(
                "cannot parse mesh file {} as glTF: {m}",
                file.display()
            ))
        };
        let json = &bytes[json];
        // What the parsed document may take, before it is parsed.
        let objects = json.iter().filter(|&&b| b == b'{').count() as u64;
        budget
            .check_transient(objects.saturating_mul(Limits::GLTF_OBJECT_BYTES))
            .map_err(|e| MeshError::exceeded(file, e))?;
        let root = gltf::json::Root::from_slice(json).map_err(|e| parse_error(e.to_string()))?;
        if let Some(path) = position_out_of_bounds(&root) {
            return Err(parse_error(format!("{path}: Index out of bounds")));
        }
        let document = gltf::Document::from_json(root).map_err(|e| match e {
            gltf::Error::Validation(errors) => parse_error(validation_message(&errors)),
            other => parse_error(other.to_string()),
        })?;
        Ok(GltfFile {
            file: file.to_path_buf(),
            document,
            bytes,
            bin,
        })
    }

    /// The bytes of the buffers whose indices `needed` holds (`None` for
    /// the others), each exactly its `byteLength` long.
    ///
    /// Before any buffer file is opened, the model file and the buffer
    /// files it needs must fit [`mesh_file_bytes`](crate::Limits::mesh_file_bytes)
    /// together, by their declared `byteLength`.
    pub(crate) fn buffers(
        &self,
        needed: &[bool],
        budget: &Budget,
    ) -> Result<Vec<Option<Vec<u8>>>, MeshError> {
        let limits = &budget.limits;
        let mut total = self.bytes.len() as u64;
        for buffer in self.document.buffers() {
            if needed.get(buffer.index()) == Some(&true)
                && matches!(buffer.source(), gltf::buffer::Source::Uri(uri) if !uri.starts_with("data:"))
            {
                total = total.saturating_add(buffer.length() as u64);
            }
        }
        if total > limits.mesh_file_bytes {
            return Err(MeshError::exceeded(
                &self.file,
                Exceeded {
                    limit: Limit::ModelBytes,
                    allowed: limits.mesh_file_bytes,
                    found: Found::Exactly(total),
                },
            ));
        }
        self.document
            .buffers()
            .map(|buffer| {
                if needed.get(buffer.index()) != Some(&true) {
                    return Ok(None);
                }
                self.buffer(&buffer, budget).map(Some)
            })
            .collect()
    }

    /// The bytes of one buffer, `byteLength` of them.
    fn buffer(&self, buffer: &gltf::Buffer, budget: &Budget) -> Result<Vec<u8>, MeshError> {
        let index = buffer.index();
        let length = buffer.length();
        let invalid =
            |m: String| MeshError::Invalid(format!("{}: buffer {index}: {m}", self.file.display()));
        let short = |what: &str, found: usize| {
            invalid(format!(
                "{what} has {found} bytes, fewer than the buffer's byteLength of {length}"
            ))
        };
        let uri = match buffer.source() {
            gltf::buffer::Source::Bin => {
                let Some(bin) = self.bin.clone() else {
                    return Err(invalid(
                        "has no uri, and the file has no BIN chunk (only a .glb has one)"
                            .to_owned(),
                    ));
                };
                if bin.len() < length {
                    return Err(short("the BIN chunk", bin.len()));
                }
                return Ok(self.bytes[bin.start..bin.start + length].to_vec());
            }
            gltf::buffer::Source::Uri(uri) => uri,
        };
        if let Some(data) = uri.strip_prefix("data:") {
            let bytes = decode_data_uri(data).map_err(invalid)?;
            if bytes.len() < length {
                return Err(short("its data: URI", bytes.len()));
            }
            return Ok(bytes[..length].to_vec());
        }
        let relative = relative_path(uri).map_err(invalid)?;
        let path = self.file.parent().unwrap_or(Path::new("")).join(relative);
        let mut f = budget
            .limits
            .open(&path, FileKind::Mesh)
            .map_err(|e| match e {
                FileError::Io { message } => {
                    invalid(format!("cannot open {}: {message}", path.display()))
                }
                refused => MeshError::File(path.clone(), refused),
            })?;
        if f.len() < length as u64 {
            return Err(short(
                &format!("the file {}", path.display()),
                f.len() as usize,
            ));
        }
        let mut bytes = Vec::with_capacity(length);
        let read = (&mut f).take(length as u64).read_to_end(&mut bytes);
        match read {
            Ok(n) if n == length => Ok(bytes),
            Ok(n) => Err(short(
                &format!("the file {} (it shrank)", path.display()),
                n,
            )),
            Err(e) => Err(invalid(format!("cannot read {}: {e}", path.display()))),
        }
    }
}

/// The path of the first primitive whose POSITION names an accessor that
/// does not exist. gltf-json 1.4's validation indexes the accessors with
/// it unchecked (`primitive_validate_hook`) and would panic; found by
/// `byte_flips_in_a_glb_never_panic` in `tests/gltf.rs`.
fn position_out_of_bounds(root: &gltf::json::Root) -> Option<String> {
    let positions = gltf::json::validation::Checked::Valid(gltf::Semantic::Positions);
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            if let Some(index) = primitive.attributes.get(&positions)
                && index.value() >= root.accessors.len()
            {
                return Some(format!(
                    "meshes[{m}].primitives[{p}].attributes[\"POSITION\"]"
                ));
            }
        }
    }
    None
}

/// The `gltf` crate's validation errors, the first few of them.
fn validation_message(errors: &[(gltf::json::Path, gltf::json::validation::Error)]) -> String {
    const SHOWN: usize = 3;
    let mut parts: Vec<String> = errors
        .iter()
        .take(SHOWN)
        .map(|(path, error)| format!("{path}: {error}"))
        .collect();
    if errors.len() > SHOWN {
        parts.push(format!("and {} more", errors.len() - SHOWN));
    }
    parts.join("; ")
}

/// The JSON chunk and the BIN chunk (if any) of a `.glb`, as ranges of `bytes`.
fn split_glb(
    bytes: &[u8],
) -> Result<(std::ops::Range<usize>, Option<std::ops::Range<usize>>), String> {
    let word = |at: usize| -> Option<u32> {
        let b = bytes.get(at..at.checked_add(4)?)?;
        Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(format!(
            "not a valid .glb: the file ends in its 12-byte header ({} bytes)",
            bytes.len()
        ));
    };
    if version != 2 {
        return Err(format!(
            "not a valid .glb: version {version}, only glTF 2.0 (version 2) is supported"
        ));
    }
    if length as usize != bytes.len() {
        let what = if (length as usize) > bytes.len() {
            "truncated"
        } else {
            "not a valid .glb"
        };
        return Err(format!(
            "{what}: the .glb header gives a length of {length} bytes, the file has {}",
            bytes.len()
        ));
    }
    let mut at = 12usize;
    let mut json = None;
    let mut bin = None;
    while at < bytes.len() {
        let (Some(len), Some(kind)) = (word(at), word(at + 4)) else {
            return Err(format!(
                "truncated: the chunk header at byte {at} ends with the file"
            ));
        };
        let start = at + 8;
        let end = start
            .checked_add(len as usize)
            .filter(|&end| end <= bytes.len())
            .ok_or_else(|| {
                format!(
                    "truncated: the chunk at byte {at} says it has {len} bytes, the file has {} \
                     after its header",
                    bytes.len() - start.min(bytes.len())
                )
            })?;
        match &kind.to_le_bytes() {
            b"JSON" if json.is_none() && at == 12 => json = Some(start..end),
            b"BIN\0" if json.is_some() && bin.is_none() => bin = Some(start..end),
            _ if json.is_none() => {
                return Err("not a valid .glb: its first chunk is not JSON".to_owned());
            }
            // Chunks of unknown types are to be ignored (glTF 2.0, 4.4.3.1).
            _ => {}
        }
        at = end;
    }
    let json = json.ok_or_else(|| "not a valid .glb: it has no JSON chunk".to_owned())?;
    Ok((json, bin))
}

/// The file path a relative URI reference names (percent-decoded); an
/// error for URIs with a scheme and for absolute paths.
fn relative_path(uri: &str) -> Result<PathBuf, String> {
    let scheme_end = uri.find(':');
    let path_start = uri.find(['/', '?', '#']).unwrap_or(uri.len());
    if scheme_end.is_some_and(|colon| colon < path_start) || uri.starts_with('/') {
        return Err(format!(
            "the uri {uri:?} is not a data: URI or a path relative to the model (only files \
             beside the model are read; nothing is downloaded)"
        ));
    }
    if uri.contains(['?', '#']) {
        return Err(format!(
            "the uri {uri:?} has a query or fragment, which a file path has not"
        ));
    }
    let mut out = Vec::with_capacity(uri.len());
    let mut bytes = uri.bytes();
    while let Some(b) = bytes.next() {
        if b != b'%' {
            out.push(b);
            continue;
        }
        let hex = |b: Option<u8>| (b? as char).to_digit(16);
        match (hex(bytes.next()), hex(bytes.next())) {
            (Some(h), Some(l)) => out.push((h * 16 + l) as u8),
            _ => return Err(format!("the uri {uri:?} has a bad percent escape")),
        }
    }
    let path = String::from_utf8(out)
        .map_err(|_| format!("the uri {uri:?} is not UTF-8 once percent-decoded"))?;
    if path.is_empty() {
        return Err("the uri is empty".to_owned());
    }
    Ok(PathBuf::from(path))
}

/// The bytes of a `data:` URI's text after `data:`: `[<media type>];base64,<data>`.
fn decode_data_uri(data: &str) -> Result<Vec<u8>, String> {
    let Some((header, payload)) = data.split_once(',') else {
        return Err("the data: URI has no `,`".to_owned());
    };
    if !header.ends_with(";base64") {
        return Err("the data: URI is not base64 (only `;base64,` data URIs are supported)".into());
    }
    decode_base64(payload).ok_or_else(|| "the data: URI's base64 is not valid".to_owned())
}

/// Standard base64 (RFC 4648, `+` and `/`), `=` padding optional; `None`
/// for any other character or a dangling final character.
fn decode_base64(text: &str) -> Option<Vec<u8>> {
    let text = text.as_bytes();
    let body = text
        .strip_suffix(b"==")
        .or_else(|| text.strip_suffix(b"="))
        .unwrap_or(text);
    let value = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        } as u32)
    };
    if body.len() % 4 == 1 || (body.len() != text.len() && !text.len().is_multiple_of(4)) {
        return None;
    }
    let mut out = Vec::with_capacity(body.len() / 4 * 3 + 2);
    for group in body.chunks(4) {
        let mut bits = 0u32;
        for &c in group {
            bits = (bits << 6) | value(c)?;
        }
        // A group of n characters carries n * 6 bits, n - 1 whole bytes.
        let bytes = group.len() - 1;
        bits <<= 6 * (4 - group.len());
        out.extend_from_slice(&bits.to_be_bytes()[1..1 + bytes]);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_decodes_the_rfc_4648_test_vectors() {
        // RFC 4648, section 10.
        for (text, bytes) in [
            ("", ""),
            ("Zg==", "f"),
            ("Zm8=", "fo"),
            ("Zm9v", "foo"),
            ("Zm9vYg==", "foob"),
            ("Zm9vYmE=", "fooba"),
            ("Zm9vYmFy", "foobar"),
        ] {
            assert_eq!(
                decode_base64(text).as_deref(),
                Some(bytes.as_bytes()),
                "{text}"
            );
        }
        // Unpadded forms, as some writers leave them.
        assert_eq!(decode_base64("Zg").as_deref(), Some(&b"f"[..]));
        assert_eq!(decode_base64("Zm8").as_deref(), Some(&b"fo"[..]));
        // "+/" are 62, 63: 111110 111111 000000 -> 0xfb 0xf0 (Python's base64 agrees).
        assert_eq!(decode_base64("+/A=").as_deref(), Some(&[0xfb, 0xf0][..]));
        for bad in ["Z", "Zg=", "Zm9v!", "Zm 9v", "Zg==Zg==", "-_=="] {
            assert_eq!(decode_base64(bad), None, "{bad}");
        }
    }

    #[test]
    fn relative_uris_are_percent_decoded_and_others_refused() {
        assert_eq!(
            relative_path("parts/my%20body.bin").unwrap(),
            PathBuf::from("parts/my body.bin")
        );
        assert_eq!(
            relative_path("../shared.bin").unwrap(),
            PathBuf::from("../shared.bin")
        );
        // A colon after the first slash is part of the path, not a scheme.
        assert_eq!(
            relative_path("a/b:c.bin").unwrap(),
            PathBuf::from("a/b:c.bin")
        );
        for bad in [
            "http://example.com/a.bin",
            "file:///etc/passwd",
            "/etc/passwd",
            "c:/models/a.bin",
            "a.bin?x=1",
            "a%2",
            "a%zz.bin",
            "",
        ] {
            assert!(relative_path(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn glb_headers_and_chunks_are_checked() {
        // 12-byte header, a 4-byte JSON chunk "{}  ", a 4-byte BIN chunk.
        let mut glb = b"glTF".to_vec();
        glb.extend(2u32.to_le_bytes());
        glb.extend(36u32.to_le_bytes());
        glb.extend(4u32.to_le_bytes());
        glb.extend(b"JSON{}  ");
        glb.extend(4u32.to_le_bytes());
        glb.extend(b"BIN\0\x01\x02\x03\x04");
        assert_eq!(glb.len(), 36);
        assert_eq!(split_glb(&glb).unwrap(), (20..24, Some(32..36)));
        // Version 1.
        let mut v1 = glb.clone();
        v1[4] = 1;
        assert!(split_glb(&v1).unwrap_err().contains("version 1"));
        // Cut short: the header's length no longer matches.
        let err = split_glb(&glb[..30]).unwrap_err();
        assert!(
            err.starts_with(
                "truncated: the .glb header gives a length of 36 bytes, the file has 30"
            ),
            "{err}"
        );
        // A chunk longer than the file.
        let mut long = glb.clone();
        long[24] = 200;
        assert!(
            split_glb(&long)
                .unwrap_err()
                .contains("says it has 200 bytes")
        );
        // Only the header.
        assert!(
            split_glb(&glb[..10])
                .unwrap_err()
                .contains("12-byte header")
        );
        // A header whose length is less than 12 (the gltf crate's own parser
        // subtracts 12 from it unchecked).
        let mut tiny = glb[..12].to_vec();
        tiny[8] = 3;
        assert!(split_glb(&tiny).is_err());
    }
}
