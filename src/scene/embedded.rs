//! # Objects carried in files
//!
//! A grasp file, a policy and a session's `config.resolved.toml` carry the object they were made for
//! ([`EmbeddedObject`]): the object file's MJCF text, the mesh files it names (binary STL, base64) and a
//! digest of both, so that `eval`, `render`, `export` and `learn --resume` rebuild the object's scene from the
//! file itself, from any folder, after the object file has moved or been deleted, and so that two objects of
//! the same name are told apart (`docs/objects.md`).
//!
//! The digest is SHA-256 (FIPS 180-4), written `sha256:<64 hex digits>`, of the object file's bytes followed,
//! for each mesh file in the order the object's `<asset>` lists them, by its file name, a NUL byte, its length
//! as 8 bytes little-endian and its bytes. An object without meshes therefore has the digest that
//! `sha256sum FILE` prints. Shipped objects (`pi2grasp:models/objects/…`) are not embedded (the binary holds
//! them, and the files `learn` wrote before stay as they are); their digest is computed the same way.
//!
//! ## References
//! - NIST FIPS 180-4, *Secure Hash Standard* (2015), Sec. 4.1.2, 4.2.2, 5.1.1, 6.2 (SHA-256).
//! - RFC 4648, *The Base16, Base32, and Base64 Data Encodings*, Sec. 4 (base64 with padding).

use serde::{Deserialize, Serialize};

/// An object as a file carries it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmbeddedObject {
    /// The object's name (the file stem of the object file).
    pub name: String,
    /// `sha256:<hex>` of the object file and its meshes (see the module docs).
    pub digest: String,
    /// The object file's MJCF text.
    pub mjcf: String,
    /// The mesh files the object's `<asset>` names, in its order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub meshes: Vec<MeshFile>,
}

/// A mesh file carried with its object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshFile {
    /// The file name, as the object's `<mesh file=…>` gives it.
    pub file: String,
    /// Its bytes, base64 (RFC 4648, with padding).
    pub base64: String,
}

impl EmbeddedObject {
    /// Embeds an object file's text and its mesh files (name, bytes).
    pub fn new(name: &str, mjcf: &str, meshes: &[(String, Vec<u8>)]) -> EmbeddedObject {
        EmbeddedObject {
            name: name.to_owned(),
            digest: object_digest(mjcf.as_bytes(), meshes),
            mjcf: mjcf.to_owned(),
            meshes: meshes
                .iter()
                .map(|(file, bytes)| MeshFile {
                    file: file.clone(),
                    base64: base64_encode(bytes),
                })
                .collect(),
        }
    }

    /// The mesh files, decoded.
    pub fn mesh_bytes(&self) -> Result<Vec<(String, Vec<u8>)>, EmbeddedError> {
        self.meshes
            .iter()
            .map(|m| {
                base64_decode(&m.base64)
                    .map(|b| (m.file.clone(), b))
                    .map_err(|source| EmbeddedError::Mesh {
                        file: m.file.clone(),
                        source,
                    })
            })
            .collect()
    }

    /// Checks that the text and meshes are the ones the digest names (a hand-edited file is refused).
    pub fn check(&self) -> Result<(), EmbeddedError> {
        let found = object_digest(self.mjcf.as_bytes(), &self.mesh_bytes()?);
        if found != self.digest {
            return Err(EmbeddedError::Digest {
                name: self.name.clone(),
                recorded: self.digest.clone(),
                found,
            });
        }
        Ok(())
    }
}

/// Why an embedded object cannot be taken as the object it records.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EmbeddedError {
    /// A mesh's base64 text does not decode.
    #[error("embedded mesh {file}: {source}")]
    Mesh {
        /// The mesh file.
        file: String,
        /// Why it does not decode.
        source: Base64Error,
    },
    /// Its text and meshes are not the ones its digest names.
    #[error(
        "the embedded object '{name}' records digest {recorded} but its text and meshes have digest {found} \
         (the file was edited)"
    )]
    Digest {
        /// The object's name.
        name: String,
        /// The digest the copy records.
        recorded: String,
        /// The digest of what it holds.
        found: String,
    },
}

/// Why a text is not [`base64_encode`]'s output.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Base64Error {
    /// Its number of symbols (whitespace skipped) is not a multiple of 4.
    #[error("base64 text of {0} symbols: expected a multiple of 4")]
    Length(usize),
    /// A character that is no base64 symbol.
    #[error("'{0}' is not a base64 symbol")]
    Symbol(char),
    /// Padding `=` other than at the end, or more than two.
    #[error("misplaced base64 padding")]
    Padding,
}

/// The digest of an object file and its meshes (see the module docs).
pub fn object_digest(mjcf: &[u8], meshes: &[(String, Vec<u8>)]) -> String {
    let mut bytes = mjcf.to_vec();
    for (file, data) in meshes {
        bytes.extend_from_slice(file.as_bytes());
        bytes.push(0);
        bytes.extend_from_slice(&(data.len() as u64).to_le_bytes());
        bytes.extend_from_slice(data);
    }
    format!("sha256:{}", hex(&sha256(&bytes)))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// SHA-256's round constants (FIPS 180-4, Sec. 4.2.2).
const K: [u32; 64] = [
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2,
];

/// SHA-256 of `data` (FIPS 180-4, Sec. 6.2).
pub fn sha256(data: &[u8]) -> [u8; 32] {
    let mut h: [u32; 8] = [
        0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab,
        0x5be0cd19,
    ];
    // Padding (Sec. 5.1.1): a 1 bit, zeros, the length in bits as 64 bits big-endian.
    let mut msg = data.to_vec();
    msg.push(0x80);
    while msg.len() % 64 != 56 {
        msg.push(0);
    }
    msg.extend_from_slice(&((data.len() as u64).wrapping_mul(8)).to_be_bytes());
    for block in msg.chunks_exact(64) {
        let mut w = [0u32; 64];
        for (t, word) in block.chunks_exact(4).enumerate() {
            w[t] = u32::from_be_bytes([word[0], word[1], word[2], word[3]]);
        }
        for t in 16..64 {
            let s0 = w[t - 15].rotate_right(7) ^ w[t - 15].rotate_right(18) ^ (w[t - 15] >> 3);
            let s1 = w[t - 2].rotate_right(17) ^ w[t - 2].rotate_right(19) ^ (w[t - 2] >> 10);
            w[t] = w[t - 16]
                .wrapping_add(s0)
                .wrapping_add(w[t - 7])
                .wrapping_add(s1);
        }
        let [mut a, mut b, mut c, mut d, mut e, mut f, mut g, mut hh] = h;
        for t in 0..64 {
            let s1 = e.rotate_right(6) ^ e.rotate_right(11) ^ e.rotate_right(25);
            let ch = (e & f) ^ (!e & g);
            let t1 = hh
                .wrapping_add(s1)
                .wrapping_add(ch)
                .wrapping_add(K[t])
                .wrapping_add(w[t]);
            let s0 = a.rotate_right(2) ^ a.rotate_right(13) ^ a.rotate_right(22);
            let maj = (a & b) ^ (a & c) ^ (b & c);
            let t2 = s0.wrapping_add(maj);
            hh = g;
            g = f;
            f = e;
            e = d.wrapping_add(t1);
            d = c;
            c = b;
            b = a;
            a = t1.wrapping_add(t2);
        }
        for (x, y) in h.iter_mut().zip([a, b, c, d, e, f, g, hh]) {
            *x = x.wrapping_add(y);
        }
    }
    let mut out = [0u8; 32];
    for (i, x) in h.iter().enumerate() {
        out[4 * i..4 * i + 4].copy_from_slice(&x.to_be_bytes());
    }
    out
}

const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Base64 with padding (RFC 4648, Sec. 4).
pub fn base64_encode(data: &[u8]) -> String {
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(B64[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Decodes [`base64_encode`]'s output (whitespace is skipped; anything else is an error).
pub(crate) fn base64_decode(text: &str) -> Result<Vec<u8>, Base64Error> {
    let symbols: Vec<u8> = text.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
    if !symbols.len().is_multiple_of(4) {
        return Err(Base64Error::Length(symbols.len()));
    }
    let value = |c: u8| -> Result<u32, Base64Error> {
        B64.iter()
            .position(|&x| x == c)
            .map(|p| p as u32)
            .ok_or(Base64Error::Symbol(c as char))
    };
    let mut out = Vec::with_capacity(symbols.len() / 4 * 3);
    let n_groups = symbols.len() / 4;
    for (g, group) in symbols.chunks_exact(4).enumerate() {
        let pad = group.iter().rev().take_while(|&&c| c == b'=').count();
        if pad > 2 || (pad > 0 && g + 1 != n_groups) {
            return Err(Base64Error::Padding);
        }
        let mut n = 0u32;
        for &c in &group[..4 - pad] {
            n = n << 6 | value(c)?;
        }
        n <<= 6 * pad as u32;
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..3 - pad]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sha256_matches_the_standard_vectors() {
        // FIPS 180-4 examples (NIST CSRC "SHA256.pdf"): "abc", the two-block message, and the empty string.
        assert_eq!(
            hex(&sha256(b"abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(
            hex(&sha256(
                b"abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"
            )),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"
        );
        assert_eq!(
            hex(&sha256(b"")),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
    }

    #[test]
    fn base64_round_trips() {
        assert_eq!(base64_encode(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64_encode(b"fo"), "Zm8=");
        assert_eq!(base64_encode(b"f"), "Zg==");
        for n in 0..70 {
            let data: Vec<u8> = (0..n).map(|i| (i * 37 + 11) as u8).collect();
            assert_eq!(base64_decode(&base64_encode(&data)).unwrap(), data);
        }
        assert!(base64_decode("Zm9v!").is_err());
        assert!(base64_decode("Zg==Zg==").is_err());
    }

    #[test]
    fn an_edited_object_is_refused() {
        let mut o = EmbeddedObject::new("box", "<mujoco/>", &[("a.stl".into(), vec![1, 2, 3])]);
        assert!(o.check().is_ok());
        assert_eq!(o.mesh_bytes().unwrap()[0].1, vec![1, 2, 3]);
        o.mjcf.push(' ');
        assert!(o.check().unwrap_err().to_string().contains("edited"));
        // Without meshes the digest is the file's SHA-256.
        assert_eq!(
            object_digest(b"abc", &[]),
            "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
