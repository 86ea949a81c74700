//! `.npz` files (a ZIP archive of `.npy` arrays) that `qpsolvers.Problem.load` reads: the eight
//! arrays P, q, G, h, A, b, lb, ub as float64, P, G and A dense. Written and read here without a
//! ZIP library (stored entries, CRC-32 checked on reading).

use std::path::Path;

use solvers::Qp;

use crate::ProblemError;

/// One named float64 array.
#[derive(Clone, Debug, PartialEq)]
pub struct NpyArray {
    /// Name (the entry is `<name>.npy`).
    pub name: String,
    /// Shape (C order).
    pub shape: Vec<usize>,
    /// Values, row-major.
    pub data: Vec<f64>,
}

fn crc32_table() -> [u32; 256] {
    let mut t = [0u32; 256];
    for (i, e) in t.iter_mut().enumerate() {
        let mut c = i as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
        *e = c;
    }
    t
}

/// CRC-32 (IEEE 802.3), as ZIP uses it.
pub fn crc32(bytes: &[u8]) -> u32 {
    let t = crc32_table();
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c = t[((c ^ u32::from(b)) & 0xff) as usize] ^ (c >> 8);
    }
    c ^ 0xFFFF_FFFF
}

fn npy_bytes(a: &NpyArray) -> Vec<u8> {
    let shape = match a.shape.len() {
        1 => format!("({},)", a.shape[0]),
        _ => format!(
            "({})",
            a.shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape}, }}");
    // Pad so that magic (6) + version (2) + length (2) + header is a multiple of 64.
    let total = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - total % 64) % 64));
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for v in &a.data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// Writes `arrays` as an `.npz` file.
pub fn write_npz(path: &Path, arrays: &[NpyArray]) -> Result<(), ProblemError> {
    let mut out = Vec::new();
    let mut central = Vec::new();
    for a in arrays {
        if a.shape.iter().product::<usize>() != a.data.len() {
            return Err(ProblemError::invalid(format!(
                "array {} has shape {:?} but {} values",
                a.name,
                a.shape,
                a.data.len()
            )));
        }
        let name = format!("{}.npy", a.name);
        let data = npy_bytes(a);
        let crc = crc32(&data);
        let offset = out.len() as u32;
        let common = |v: &mut Vec<u8>| {
            v.extend_from_slice(&20u16.to_le_bytes()); // version needed
            v.extend_from_slice(&0u16.to_le_bytes()); // flags
            v.extend_from_slice(&0u16.to_le_bytes()); // stored
            v.extend_from_slice(&0u16.to_le_bytes()); // time
            v.extend_from_slice(&0x0021u16.to_le_bytes()); // date 1980-01-01
            v.extend_from_slice(&crc.to_le_bytes());
            v.extend_from_slice(&(data.len() as u32).to_le_bytes());
            v.extend_from_slice(&(data.len() as u32).to_le_bytes());
            v.extend_from_slice(&(name.len() as u16).to_le_bytes());
            v.extend_from_slice(&0u16.to_le_bytes()); // extra
        };
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        common(&mut out);
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(&data);
        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        central.extend_from_slice(&20u16.to_le_bytes()); // made by
        common(&mut central);
        central.extend_from_slice(&0u16.to_le_bytes()); // comment
        central.extend_from_slice(&0u16.to_le_bytes()); // disk
        central.extend_from_slice(&0u16.to_le_bytes()); // internal attributes
        central.extend_from_slice(&0u32.to_le_bytes()); // external attributes
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(name.as_bytes());
    }
    let cd_offset = out.len() as u32;
    out.extend_from_slice(&central);
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&(arrays.len() as u16).to_le_bytes());
    out.extend_from_slice(&(arrays.len() as u16).to_le_bytes());
    out.extend_from_slice(&(central.len() as u32).to_le_bytes());
    out.extend_from_slice(&cd_offset.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    std::fs::write(path, out).map_err(|source| ProblemError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// Reads an `.npz` file written by [`write_npz`] (stored float64 entries).
pub fn read_npz(path: &Path) -> Result<Vec<NpyArray>, ProblemError> {
    let bytes = std::fs::read(path).map_err(|source| ProblemError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let bad = |why: &str| ProblemError::Corrupt {
        path: path.display().to_string(),
        reason: why.to_string(),
    };
    let u16_at = |p: usize| {
        bytes
            .get(p..p + 2)
            .map(|b| u16::from_le_bytes([b[0], b[1]]) as usize)
    };
    let u32_at = |p: usize| {
        bytes
            .get(p..p + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
    };
    let mut arrays = Vec::new();
    let mut pos = 0;
    while u32_at(pos) == Some(0x0403_4b50) {
        let method = u16_at(pos + 8).ok_or_else(|| bad("truncated header"))?;
        let crc = u32_at(pos + 14).ok_or_else(|| bad("truncated header"))? as u32;
        let size = u32_at(pos + 18).ok_or_else(|| bad("truncated header"))?;
        let name_len = u16_at(pos + 26).ok_or_else(|| bad("truncated header"))?;
        let extra = u16_at(pos + 28).ok_or_else(|| bad("truncated header"))?;
        if method != 0 {
            return Err(bad("compressed entries are not supported"));
        }
        let name_start = pos + 30;
        let data_start = name_start + name_len + extra;
        let name = bytes
            .get(name_start..name_start + name_len)
            .ok_or_else(|| bad("truncated name"))?;
        let data = bytes
            .get(data_start..data_start + size)
            .ok_or_else(|| bad("truncated entry"))?;
        if crc32(data) != crc {
            return Err(bad("CRC mismatch"));
        }
        let name = String::from_utf8_lossy(name)
            .trim_end_matches(".npy")
            .to_string();
        arrays.push(parse_npy(&name, data).ok_or_else(|| bad("malformed .npy entry"))?);
        pos = data_start + size;
    }
    if arrays.is_empty() {
        return Err(bad("no entries"));
    }
    Ok(arrays)
}

fn parse_npy(name: &str, data: &[u8]) -> Option<NpyArray> {
    if !data.starts_with(b"\x93NUMPY\x01\x00") {
        return None;
    }
    let hlen = u16::from_le_bytes([*data.get(8)?, *data.get(9)?]) as usize;
    let header = std::str::from_utf8(data.get(10..10 + hlen)?).ok()?;
    if !header.contains("'<f8'") || header.contains("'fortran_order': True") {
        return None;
    }
    let s = header.split("'shape': (").nth(1)?.split(')').next()?;
    let shape: Vec<usize> = s
        .split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(|t| t.parse().ok())
        .collect::<Option<_>>()?;
    let body = data.get(10 + hlen..)?;
    let count: usize = shape.iter().product();
    if body.len() != 8 * count {
        return None;
    }
    let values = body
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    Some(NpyArray {
        name: name.to_string(),
        shape,
        data: values,
    })
}

/// The eight qpsolvers arrays of a QP. Rows of G whose h is +∞ never bind and are left out.
pub fn qp_arrays(qp: &Qp) -> Vec<NpyArray> {
    let n = qp.n();
    let keep: Vec<usize> = (0..qp.n_ineq())
        .filter(|&i| qp.h()[i].is_finite())
        .collect();
    let g = qp.g().select_rows(&keep, &vec![1.0; keep.len()]);
    let arr = |name: &str, shape: Vec<usize>, data: Vec<f64>| NpyArray {
        name: name.into(),
        shape,
        data,
    };
    vec![
        arr("P", vec![n, n], qp.p().to_dense()),
        arr("q", vec![n], qp.q().to_vec()),
        arr("G", vec![keep.len(), n], g.to_dense()),
        arr(
            "h",
            vec![keep.len()],
            keep.iter().map(|&i| qp.h()[i]).collect(),
        ),
        arr("A", vec![qp.n_eq(), n], qp.a().to_dense()),
        arr("b", vec![qp.n_eq()], qp.b().to_vec()),
        arr("lb", vec![n], qp.lb().to_vec()),
        arr("ub", vec![n], qp.ub().to_vec()),
    ]
}

/// Writes a QP as a qpsolvers `.npz` file.
pub fn export_qp(qp: &Qp, path: &Path) -> Result<(), ProblemError> {
    write_npz(path, &qp_arrays(qp))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_matches_the_standard_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn npz_round_trip() {
        let dir = std::env::temp_dir().join(format!("hqpbench-npz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.npz");
        let arrays = vec![
            NpyArray {
                name: "P".into(),
                shape: vec![2, 2],
                data: vec![1.0, 2.0, 3.0, 4.0],
            },
            NpyArray {
                name: "h".into(),
                shape: vec![0],
                data: vec![],
            },
            NpyArray {
                name: "lb".into(),
                shape: vec![2],
                data: vec![f64::NEG_INFINITY, 0.5],
            },
        ];
        write_npz(&path, &arrays).unwrap();
        let back = read_npz(&path).unwrap();
        assert_eq!(back.len(), 3);
        assert_eq!(back[0], arrays[0]);
        assert_eq!(back[1], arrays[1]);
        assert_eq!(back[2].data[0], f64::NEG_INFINITY);
        // A damaged byte in the data fails the CRC.
        let mut bytes = std::fs::read(&path).unwrap();
        let k = bytes.len() / 3;
        bytes[k] ^= 0xff;
        std::fs::write(&path, &bytes).unwrap();
        assert!(read_npz(&path).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
