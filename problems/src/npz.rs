//! `.npz` files (a ZIP archive of `.npy` arrays), written and read here without a ZIP library
//! (stored entries, CRC-32 checked on reading), in two layouts:
//!
//! - qpsolvers' ([`export_qp`]): the eight arrays P, q, G, h, A, b, lb, ub as float64, P, G and
//!   A dense, rows of G with h = +∞ dropped — what `qpsolvers.Problem.load` reads;
//! - the peers harness's, format `hqpbench-peers/1` ([`export_peers_qp`], [`read_peers_qp`]):
//!   q, h, b, lb, ub as float64 and each of P, G, A in CSC form, `M_shape`, `M_indptr`,
//!   `M_indices` (int64) and `M_data` (float64), every row kept (h may hold +∞), so that the
//!   problem read back is the exported one, bit for bit.

use std::path::Path;

use solvers::{CscMatrix, Qp};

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

/// One named int64 array.
#[derive(Clone, Debug, PartialEq)]
pub struct NpyIntArray {
    /// Name (the entry is `<name>.npy`).
    pub name: String,
    /// Shape (C order).
    pub shape: Vec<usize>,
    /// Values, row-major.
    pub data: Vec<i64>,
}

/// An array of either supported dtype (`'<f8'` or `'<i8'`).
#[derive(Clone, Debug, PartialEq)]
pub enum NpyEntry {
    /// float64.
    Float(NpyArray),
    /// int64.
    Int(NpyIntArray),
}

impl NpyEntry {
    /// The entry's name.
    pub fn name(&self) -> &str {
        match self {
            Self::Float(a) => &a.name,
            Self::Int(a) => &a.name,
        }
    }

    /// The entry's shape.
    pub fn shape(&self) -> &[usize] {
        match self {
            Self::Float(a) => &a.shape,
            Self::Int(a) => &a.shape,
        }
    }

    fn len(&self) -> usize {
        match self {
            Self::Float(a) => a.data.len(),
            Self::Int(a) => a.data.len(),
        }
    }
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

fn npy_bytes(a: &NpyEntry) -> Vec<u8> {
    let dims = a.shape();
    let shape = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!(
            "({})",
            dims.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let descr = match a {
        NpyEntry::Float(_) => "<f8",
        NpyEntry::Int(_) => "<i8",
    };
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    // Pad so that magic (6) + version (2) + length (2) + header is a multiple of 64.
    let total = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - total % 64) % 64));
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    match a {
        NpyEntry::Float(a) => a
            .data
            .iter()
            .for_each(|v| out.extend_from_slice(&v.to_le_bytes())),
        NpyEntry::Int(a) => a
            .data
            .iter()
            .for_each(|v| out.extend_from_slice(&v.to_le_bytes())),
    }
    out
}

/// Writes float64 `arrays` as an `.npz` file.
pub fn write_npz(path: &Path, arrays: &[NpyArray]) -> Result<(), ProblemError> {
    let entries: Vec<NpyEntry> = arrays.iter().cloned().map(NpyEntry::Float).collect();
    write_npz_entries(path, &entries)
}

/// Writes `arrays` (float64 or int64) as an `.npz` file.
pub fn write_npz_entries(path: &Path, arrays: &[NpyEntry]) -> Result<(), ProblemError> {
    let mut out = Vec::new();
    let mut central = Vec::new();
    for a in arrays {
        if a.shape().iter().product::<usize>() != a.len() {
            return Err(ProblemError::invalid(format!(
                "array {} has shape {:?} but {} values",
                a.name(),
                a.shape(),
                a.len()
            )));
        }
        let name = format!("{}.npy", a.name());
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

/// Reads an `.npz` file of float64 arrays written by [`write_npz`] (an int64 entry is an error).
pub fn read_npz(path: &Path) -> Result<Vec<NpyArray>, ProblemError> {
    read_npz_entries(path)?
        .into_iter()
        .map(|e| match e {
            NpyEntry::Float(a) => Ok(a),
            NpyEntry::Int(a) => Err(ProblemError::Corrupt {
                path: path.display().to_string(),
                reason: format!("array {} is int64, expected float64", a.name),
            }),
        })
        .collect()
}

/// Reads an `.npz` file of stored (uncompressed) float64 and int64 entries, as
/// [`write_npz_entries`] and numpy's `savez` write them.
pub fn read_npz_entries(path: &Path) -> Result<Vec<NpyEntry>, ProblemError> {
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
        let mut size = u32_at(pos + 18).ok_or_else(|| bad("truncated header"))?;
        let name_len = u16_at(pos + 26).ok_or_else(|| bad("truncated header"))?;
        let extra = u16_at(pos + 28).ok_or_else(|| bad("truncated header"))?;
        if method != 0 {
            return Err(bad("compressed entries are not supported"));
        }
        let name_start = pos + 30;
        let data_start = name_start + name_len + extra;
        if size == 0xFFFF_FFFF {
            // ZIP64 (numpy's savez forces it): the sizes are in the extra field 0x0001.
            size = zip64_size(&bytes, name_start + name_len, extra)
                .ok_or_else(|| bad("ZIP64 entry without its size"))?;
        }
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
        arrays.push(
            parse_npy(&name, data)
                .ok_or_else(|| bad(&format!("malformed or unsupported .npy entry {name}")))?,
        );
        pos = data_start + size;
    }
    if arrays.is_empty() {
        return Err(bad("no entries"));
    }
    Ok(arrays)
}

/// The uncompressed size in a local header's ZIP64 extra field (id 0x0001: uncompressed size,
/// then compressed size, both u64).
fn zip64_size(bytes: &[u8], start: usize, len: usize) -> Option<usize> {
    let extra = bytes.get(start..start + len)?;
    let mut p = 0;
    while p + 4 <= extra.len() {
        let id = u16::from_le_bytes([extra[p], extra[p + 1]]);
        let n = u16::from_le_bytes([extra[p + 2], extra[p + 3]]) as usize;
        if id == 0x0001 && n >= 8 {
            let v = u64::from_le_bytes(extra.get(p + 4..p + 12)?.try_into().ok()?);
            return usize::try_from(v).ok();
        }
        p += 4 + n;
    }
    None
}

/// One `.npy` entry: format version 1.0 (numpy's for every header under 64 KiB), C order,
/// dtype `'<f8'` or `'<i8'`.
fn parse_npy(name: &str, data: &[u8]) -> Option<NpyEntry> {
    if !data.starts_with(b"\x93NUMPY\x01\x00") {
        return None;
    }
    let hlen = u16::from_le_bytes([*data.get(8)?, *data.get(9)?]) as usize;
    let header = std::str::from_utf8(data.get(10..10 + hlen)?).ok()?;
    if header.contains("'fortran_order': True") {
        return None;
    }
    let float = header.contains("'descr': '<f8'");
    if !float && !header.contains("'descr': '<i8'") {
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
    let bytes = |c: &[u8]| -> [u8; 8] { c.try_into().expect("chunks of 8 bytes") };
    let name = name.to_string();
    Some(if float {
        NpyEntry::Float(NpyArray {
            name,
            shape,
            data: body
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(bytes(c)))
                .collect(),
        })
    } else {
        NpyEntry::Int(NpyIntArray {
            name,
            shape,
            data: body
                .chunks_exact(8)
                .map(|c| i64::from_le_bytes(bytes(c)))
                .collect(),
        })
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

/// Format tag of the peers harness's export folder (its `manifest.json`; see `peers/README.md`).
pub const PEERS_FORMAT: &str = "hqpbench-peers/1";

fn csc_entries(name: &str, m: &CscMatrix) -> [NpyEntry; 4] {
    let ints = |suffix: &str, v: Vec<i64>| {
        NpyEntry::Int(NpyIntArray {
            name: format!("{name}_{suffix}"),
            shape: vec![v.len()],
            data: v,
        })
    };
    // Indices are far below 2⁶³: the conversion cannot wrap.
    let as_i64 = |v: &[usize]| v.iter().map(|&i| i as i64).collect::<Vec<_>>();
    [
        ints("shape", vec![m.nrows() as i64, m.ncols() as i64]),
        ints("indptr", as_i64(m.col_ptr())),
        ints("indices", as_i64(m.row_idx())),
        NpyEntry::Float(NpyArray {
            name: format!("{name}_data"),
            shape: vec![m.nnz()],
            data: m.values().to_vec(),
        }),
    ]
}

/// The arrays of a QP in the peers format: q, h, b, lb, ub, then P, G, A in CSC form. Every
/// row is kept (h may hold +∞), P whole, explicit zeros kept.
pub fn peers_arrays(qp: &Qp) -> Vec<NpyEntry> {
    let vector = |name: &str, v: &[f64]| {
        NpyEntry::Float(NpyArray {
            name: name.into(),
            shape: vec![v.len()],
            data: v.to_vec(),
        })
    };
    let mut out = vec![
        vector("q", qp.q()),
        vector("h", qp.h()),
        vector("b", qp.b()),
        vector("lb", qp.lb()),
        vector("ub", qp.ub()),
    ];
    out.extend(csc_entries("P", qp.p()));
    out.extend(csc_entries("G", qp.g()));
    out.extend(csc_entries("A", qp.a()));
    out
}

/// Writes a QP as a peers-format `.npz` file.
pub fn export_peers_qp(qp: &Qp, path: &Path) -> Result<(), ProblemError> {
    write_npz_entries(path, &peers_arrays(qp))
}

/// Reads a peers-format `.npz` file back into a (validated) QP: the problem the peers solved.
pub fn read_peers_qp(path: &Path) -> Result<Qp, ProblemError> {
    let entries = read_npz_entries(path)?;
    let bad = |reason: String| ProblemError::Corrupt {
        path: path.display().to_string(),
        reason,
    };
    let find = |name: &str| {
        entries
            .iter()
            .find(|e| e.name() == name)
            .ok_or_else(|| bad(format!("no array {name}")))
    };
    let floats = |name: &str| match find(name)? {
        NpyEntry::Float(a) if a.shape.len() == 1 => Ok(a.data.clone()),
        NpyEntry::Float(a) => Err(bad(format!("{name} has shape {:?}, expected 1-D", a.shape))),
        NpyEntry::Int(_) => Err(bad(format!("{name} is int64, expected float64"))),
    };
    let indices = |name: &str| match find(name)? {
        NpyEntry::Int(a) if a.shape.len() == 1 => a
            .data
            .iter()
            .map(|&v| usize::try_from(v).map_err(|_| bad(format!("{name} holds {v}"))))
            .collect::<Result<Vec<usize>, _>>(),
        NpyEntry::Int(a) => Err(bad(format!("{name} has shape {:?}, expected 1-D", a.shape))),
        NpyEntry::Float(_) => Err(bad(format!("{name} is float64, expected int64"))),
    };
    let matrix = |m: &str| -> Result<CscMatrix, ProblemError> {
        let shape = indices(&format!("{m}_shape"))?;
        let [nrows, ncols] = shape[..] else {
            return Err(bad(format!(
                "{m}_shape has {} entries, expected 2",
                shape.len()
            )));
        };
        CscMatrix::new(
            nrows,
            ncols,
            indices(&format!("{m}_indptr"))?,
            indices(&format!("{m}_indices"))?,
            floats(&format!("{m}_data"))?,
        )
        .map_err(|e| bad(format!("{m}: {e}")))
    };
    Qp::builder(matrix("P")?, floats("q")?)
        .inequalities(matrix("G")?, floats("h")?)
        .equalities(matrix("A")?, floats("b")?)
        .bounds(floats("lb")?, floats("ub")?)
        .build()
        .map_err(|e| bad(e.to_string()))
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

    fn small_qp() -> Qp {
        // h = +∞ on the second row, an infinite and a finite bound, an explicit zero in A.
        let p = CscMatrix::from_dense(2, 2, &[2.0, 0.5, 0.5, 1.0]).unwrap();
        let g = CscMatrix::from_dense(2, 2, &[1.0, 1.0, -1.0, 0.0]).unwrap();
        let a = CscMatrix::new(1, 2, vec![0, 1, 2], vec![0, 0], vec![1.0, 0.0]).unwrap();
        Qp::builder(p, vec![1.0, -1.0])
            .inequalities(g, vec![1.0, f64::INFINITY])
            .equalities(a, vec![0.25])
            .bounds(vec![f64::NEG_INFINITY, 0.0], vec![3.0, f64::INFINITY])
            .build()
            .unwrap()
    }

    #[test]
    fn peers_format_round_trips_exactly_with_int64_indices() {
        let dir = std::env::temp_dir().join(format!("hqpbench-peers-npz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("p.npz");
        let qp = small_qp();
        export_peers_qp(&qp, &path).unwrap();
        let entries = read_npz_entries(&path).unwrap();
        let names: Vec<&str> = entries.iter().map(NpyEntry::name).collect();
        assert_eq!(
            names,
            [
                "q",
                "h",
                "b",
                "lb",
                "ub",
                "P_shape",
                "P_indptr",
                "P_indices",
                "P_data",
                "G_shape",
                "G_indptr",
                "G_indices",
                "G_data",
                "A_shape",
                "A_indptr",
                "A_indices",
                "A_data"
            ]
        );
        let bytes = std::fs::read(&path).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        assert!(text.contains("'descr': '<i8'") && text.contains("'descr': '<f8'"));
        assert_eq!(
            entries[9],
            NpyEntry::Int(NpyIntArray {
                name: "G_shape".into(),
                shape: vec![2],
                data: vec![2, 2]
            })
        );
        let back = read_peers_qp(&path).unwrap();
        assert_eq!(back, qp);
        assert_eq!(back.h()[1], f64::INFINITY);
        assert_eq!(back.a().nnz(), 2, "the explicit zero is kept");
        // The float-only reader refuses the int64 entries instead of misreading them.
        assert!(read_npz(&path).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn peers_reader_names_what_is_wrong() {
        let dir = std::env::temp_dir().join(format!("hqpbench-peers-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.npz");
        let qp = small_qp();
        let mut arrays = peers_arrays(&qp);
        // A row index out of range.
        if let NpyEntry::Int(a) = &mut arrays[7] {
            a.data[0] = 7;
        }
        write_npz_entries(&path, &arrays).unwrap();
        let e = read_peers_qp(&path).unwrap_err().to_string();
        assert!(e.contains("P:") && e.contains("row index 7"), "{e}");
        // A missing array.
        let short: Vec<NpyEntry> = peers_arrays(&qp).into_iter().skip(1).collect();
        write_npz_entries(&path, &short).unwrap();
        let e = read_peers_qp(&path).unwrap_err().to_string();
        assert!(e.contains("no array q"), "{e}");
        // A negative index.
        let mut arrays = peers_arrays(&qp);
        if let NpyEntry::Int(a) = &mut arrays[5] {
            a.data[0] = -2;
        }
        write_npz_entries(&path, &arrays).unwrap();
        let e = read_peers_qp(&path).unwrap_err().to_string();
        assert!(e.contains("P_shape holds -2"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn zip64_local_headers_are_read() {
        // numpy's savez writes ZIP64 local headers (sizes 0xFFFFFFFF, the real ones in the
        // extra field 0x0001): rebuild one from a plain file and read it.
        let arrays = vec![NpyArray {
            name: "q".into(),
            shape: vec![2],
            data: vec![1.5, -2.0],
        }];
        let entry = npy_bytes(&NpyEntry::Float(arrays[0].clone()));
        let name = b"q.npy";
        let mut out = Vec::new();
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        out.extend_from_slice(&45u16.to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes());
        out.extend_from_slice(&0u32.to_le_bytes());
        out.extend_from_slice(&crc32(&entry).to_le_bytes());
        out.extend_from_slice(&0xFFFF_FFFFu32.to_le_bytes());
        out.extend_from_slice(&0xFFFF_FFFFu32.to_le_bytes());
        out.extend_from_slice(&(name.len() as u16).to_le_bytes());
        out.extend_from_slice(&20u16.to_le_bytes());
        out.extend_from_slice(name);
        out.extend_from_slice(&1u16.to_le_bytes());
        out.extend_from_slice(&16u16.to_le_bytes());
        out.extend_from_slice(&(entry.len() as u64).to_le_bytes());
        out.extend_from_slice(&(entry.len() as u64).to_le_bytes());
        out.extend_from_slice(&entry);
        let dir = std::env::temp_dir().join(format!("hqpbench-zip64-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("z.npz");
        std::fs::write(&path, &out).unwrap();
        assert_eq!(read_npz(&path).unwrap(), arrays);
        std::fs::remove_dir_all(&dir).ok();
    }
}
