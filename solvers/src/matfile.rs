//! A reader for MATLAB level-5 `.mat` files: numeric arrays (dense and sparse), compressed or
//! not, in either byte order. Every offset is checked: a malformed or truncated file is a
//! [`MatError`], never a panic.

use std::io::Read;
use std::path::Path;

use thiserror::Error;

use crate::CscMatrix;

/// Why a `.mat` file could not be read.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MatError {
    /// The file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// File path.
        path: String,
        /// Cause.
        source: std::io::Error,
    },
    /// The 128-byte header is missing or not a level-5 MAT header.
    #[error("not a MATLAB level-5 MAT file: {0}")]
    NotMat(String),
    /// The file ends inside an element.
    #[error("truncated MAT file: {0}")]
    Truncated(String),
    /// A compressed element does not inflate.
    #[error("cannot decompress element at byte {offset}: {reason}")]
    Decompress {
        /// Byte offset of the element.
        offset: usize,
        /// Cause.
        reason: String,
    },
    /// An element is inconsistent.
    #[error("malformed MAT element: {0}")]
    Malformed(String),
    /// A variable the caller needs is absent or of the wrong kind.
    #[error("variable {name:?}: {reason}")]
    Variable {
        /// Variable name.
        name: String,
        /// What is wrong.
        reason: String,
    },
}

/// One variable of a MAT file.
#[derive(Clone, Debug, PartialEq)]
pub enum MatArray {
    /// A real numeric array, column-major, converted to f64.
    Dense {
        /// Rows.
        rows: usize,
        /// Columns (product of all trailing dimensions).
        cols: usize,
        /// Column-major values.
        data: Vec<f64>,
    },
    /// A real sparse matrix.
    Sparse(CscMatrix),
    /// An array of a class this reader does not convert (cell, struct, char, complex…).
    Unsupported {
        /// MATLAB class code.
        class: u8,
    },
}

/// The variables of a MAT file, in file order.
#[derive(Clone, Debug, Default)]
pub struct MatFile {
    /// `(name, array)` pairs.
    pub variables: Vec<(String, MatArray)>,
}

const MI_INT8: u32 = 1;
const MI_UINT8: u32 = 2;
const MI_INT16: u32 = 3;
const MI_UINT16: u32 = 4;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_SINGLE: u32 = 7;
const MI_DOUBLE: u32 = 9;
const MI_INT64: u32 = 12;
const MI_UINT64: u32 = 13;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;

const MX_SPARSE: u8 = 5;
const MX_DOUBLE: u8 = 6;
const MX_UINT64: u8 = 15;
const FLAG_COMPLEX: u32 = 0x0800;

/// Largest inflated size accepted for one element (guards against decompression bombs).
const MAX_INFLATED: u64 = 1 << 31;

struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
    big_endian: bool,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], MatError> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.buf.len())
            .ok_or_else(|| {
                MatError::Truncated(format!("{what} needs {n} bytes at offset {}", self.pos))
            })?;
        let s = &self.buf[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn u32(&mut self, what: &str) -> Result<u32, MatError> {
        let b: [u8; 4] = self.take(4, what)?.try_into().expect("4 bytes");
        Ok(if self.big_endian {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        })
    }

    fn at_end(&self) -> bool {
        self.pos >= self.buf.len()
    }

    /// Reads a tag; returns (type, data bytes) and advances past the data and its padding.
    fn element(&mut self) -> Result<(u32, &'a [u8]), MatError> {
        let first = self.u32("element tag")?;
        if first >> 16 != 0 {
            // Small data element: 2-byte size, 2-byte type, 4 bytes of data.
            let ty = first & 0xffff;
            let n = (first >> 16) as usize;
            if n > 4 {
                return Err(MatError::Malformed(format!("small element of {n} bytes")));
            }
            let data = self.take(4, "small element data")?;
            return Ok((ty, &data[..n]));
        }
        let n = self.u32("element size")? as usize;
        let data = self.take(n, "element data")?;
        if first != MI_COMPRESSED {
            let pad = (8 - n % 8) % 8;
            // The last element of a stream may omit its padding.
            let pad = pad.min(self.buf.len() - self.pos);
            self.pos += pad;
        }
        Ok((first, data))
    }
}

#[allow(clippy::modulo_one)] // the conversion macro also serves 1-byte types
fn numbers(ty: u32, data: &[u8], big_endian: bool) -> Result<Vec<f64>, MatError> {
    macro_rules! conv {
        ($t:ty, $n:expr) => {{
            if data.len() % $n != 0 {
                return Err(MatError::Malformed(format!(
                    "{} bytes is not a whole number of {}-byte values",
                    data.len(),
                    $n
                )));
            }
            data.chunks_exact($n)
                .map(|c| {
                    let b: [u8; $n] = c.try_into().expect("chunk size");
                    (if big_endian {
                        <$t>::from_be_bytes(b)
                    } else {
                        <$t>::from_le_bytes(b)
                    }) as f64
                })
                .collect()
        }};
    }
    Ok(match ty {
        MI_INT8 => conv!(i8, 1),
        MI_UINT8 => conv!(u8, 1),
        MI_INT16 => conv!(i16, 2),
        MI_UINT16 => conv!(u16, 2),
        MI_INT32 => conv!(i32, 4),
        MI_UINT32 => conv!(u32, 4),
        MI_SINGLE => conv!(f32, 4),
        MI_DOUBLE => conv!(f64, 8),
        MI_INT64 => conv!(i64, 8),
        MI_UINT64 => conv!(u64, 8),
        other => return Err(MatError::Malformed(format!("unexpected data type {other}"))),
    })
}

fn indices(ty: u32, data: &[u8], big_endian: bool, what: &str) -> Result<Vec<usize>, MatError> {
    numbers(ty, data, big_endian)?
        .into_iter()
        .map(|v| {
            if v >= 0.0 && v.fract() == 0.0 && v < usize::MAX as f64 {
                Ok(v as usize)
            } else {
                Err(MatError::Malformed(format!(
                    "{what} holds the invalid index {v}"
                )))
            }
        })
        .collect()
}

/// Parses the body of an miMATRIX element.
fn matrix(body: &[u8], big_endian: bool) -> Result<(String, MatArray), MatError> {
    let mut r = Reader {
        buf: body,
        pos: 0,
        big_endian,
    };
    let (ty, flags) = r.element()?;
    if ty != MI_UINT32 || flags.len() != 8 {
        return Err(MatError::Malformed("array flags missing".into()));
    }
    let word = numbers(MI_UINT32, &flags[..4], big_endian)?[0] as u32;
    let class = (word & 0xff) as u8;
    let complex = word & FLAG_COMPLEX != 0;
    let (ty, dims) = r.element()?;
    let dims = indices(ty, dims, big_endian, "dimensions")?;
    if dims.len() < 2 {
        return Err(MatError::Malformed(format!("{} dimensions", dims.len())));
    }
    let (ty, name) = r.element()?;
    if ty != MI_INT8 && ty != MI_UINT8 {
        return Err(MatError::Malformed("array name missing".into()));
    }
    let name = String::from_utf8_lossy(name).into_owned();
    let rows = dims[0];
    let cols = dims[1..]
        .iter()
        .try_fold(1usize, |a, &d| a.checked_mul(d))
        .ok_or_else(|| MatError::Malformed("dimensions overflow".into()))?;
    if complex || !(class == MX_SPARSE || (MX_DOUBLE..=MX_UINT64).contains(&class)) {
        return Ok((name, MatArray::Unsupported { class }));
    }
    if class == MX_SPARSE {
        let (ty, ir) = r.element()?;
        let ir = indices(ty, ir, big_endian, "sparse row indices")?;
        let (ty, jc) = r.element()?;
        let jc = indices(ty, jc, big_endian, "sparse column pointers")?;
        if jc.len() != cols + 1 {
            return Err(MatError::Malformed(format!(
                "sparse {name}: {} column pointers for {cols} columns",
                jc.len()
            )));
        }
        let nnz = jc[cols];
        let pr = if r.at_end() {
            // Logical sparse arrays may omit their values: all ones.
            vec![1.0; nnz]
        } else {
            let (ty, pr) = r.element()?;
            numbers(ty, pr, big_endian)?
        };
        if ir.len() < nnz || pr.len() < nnz {
            return Err(MatError::Malformed(format!(
                "sparse {name}: {nnz} entries but {} row indices and {} values",
                ir.len(),
                pr.len()
            )));
        }
        // Writers other than MATLAB (scipy) may leave row indices unsorted within a column:
        // rebuild through triplets, which sorts them and sums duplicates.
        let mut col_of = Vec::with_capacity(nnz);
        for j in 0..cols {
            if jc[j] > jc[j + 1] || jc[j + 1] > nnz {
                return Err(MatError::Malformed(format!(
                    "sparse {name}: column pointers decrease"
                )));
            }
            col_of.extend(std::iter::repeat_n(j, jc[j + 1] - jc[j]));
        }
        let m = CscMatrix::from_triplets(rows, cols, &ir[..nnz], &col_of, &pr[..nnz])
            .map_err(|e| MatError::Malformed(format!("sparse {name}: {e}")))?;
        return Ok((name, MatArray::Sparse(m)));
    }
    let (ty, pr) = r.element()?;
    let data = numbers(ty, pr, big_endian)?;
    if data.len() != rows * cols {
        return Err(MatError::Malformed(format!(
            "{name}: {} values for a {rows} × {cols} array",
            data.len()
        )));
    }
    Ok((name, MatArray::Dense { rows, cols, data }))
}

impl MatFile {
    /// Reads and parses a file.
    pub fn read(path: &Path) -> Result<Self, MatError> {
        let bytes = std::fs::read(path).map_err(|source| MatError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::parse(&bytes)
    }

    /// Parses the bytes of a MAT file.
    pub fn parse(bytes: &[u8]) -> Result<Self, MatError> {
        if bytes.len() < 128 {
            return Err(MatError::NotMat(format!(
                "{} bytes, shorter than the header",
                bytes.len()
            )));
        }
        let big_endian = match &bytes[126..128] {
            b"IM" => false,
            b"MI" => true,
            other => return Err(MatError::NotMat(format!("endian indicator {other:?}"))),
        };
        if !bytes.starts_with(b"MATLAB 5.0") {
            return Err(MatError::NotMat(
                "header text does not start with \"MATLAB 5.0\"".into(),
            ));
        }
        let mut r = Reader {
            buf: bytes,
            pos: 128,
            big_endian,
        };
        let mut variables = Vec::new();
        while !r.at_end() {
            let offset = r.pos;
            let (ty, data) = r.element()?;
            let inflated;
            let (ty, body) = if ty == MI_COMPRESSED {
                let mut out = Vec::new();
                flate2::read::ZlibDecoder::new(data)
                    .take(MAX_INFLATED)
                    .read_to_end(&mut out)
                    .map_err(|e| MatError::Decompress {
                        offset,
                        reason: e.to_string(),
                    })?;
                inflated = out;
                let mut inner = Reader {
                    buf: &inflated,
                    pos: 0,
                    big_endian,
                };
                let (ty, body) = inner.element()?;
                (ty, body)
            } else {
                (ty, data)
            };
            if ty == MI_MATRIX {
                variables.push(matrix(body, big_endian)?);
            }
        }
        Ok(Self { variables })
    }

    /// The variable called `name`.
    pub fn get(&self, name: &str) -> Option<&MatArray> {
        self.variables
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, a)| a)
    }

    /// A numeric variable as a vector (any shape, column-major), or an error.
    pub fn vector(&self, name: &str) -> Result<Vec<f64>, MatError> {
        match self.get(name) {
            Some(MatArray::Dense { data, .. }) => Ok(data.clone()),
            Some(MatArray::Sparse(m)) => Ok({
                let d = m.to_dense();
                // Column-major order.
                let mut v = vec![0.0; d.len()];
                for i in 0..m.nrows() {
                    for j in 0..m.ncols() {
                        v[j * m.nrows() + i] = d[i * m.ncols() + j];
                    }
                }
                v
            }),
            Some(MatArray::Unsupported { class }) => Err(MatError::Variable {
                name: name.into(),
                reason: format!("unsupported class {class}"),
            }),
            None => Err(MatError::Variable {
                name: name.into(),
                reason: "missing".into(),
            }),
        }
    }

    /// A scalar variable.
    pub fn scalar(&self, name: &str) -> Result<f64, MatError> {
        let v = self.vector(name)?;
        match v.as_slice() {
            [x] => Ok(*x),
            _ => Err(MatError::Variable {
                name: name.into(),
                reason: format!("expected a scalar, found {} values", v.len()),
            }),
        }
    }

    /// A matrix variable as CSC (dense arrays are converted).
    pub fn sparse(&self, name: &str) -> Result<CscMatrix, MatError> {
        match self.get(name) {
            Some(MatArray::Sparse(m)) => Ok(m.clone()),
            Some(MatArray::Dense { rows, cols, data }) => {
                let mut row_major = vec![0.0; data.len()];
                for j in 0..*cols {
                    for i in 0..*rows {
                        row_major[i * cols + j] = data[j * rows + i];
                    }
                }
                CscMatrix::from_dense(*rows, *cols, &row_major).map_err(|e| MatError::Variable {
                    name: name.into(),
                    reason: e.to_string(),
                })
            }
            Some(MatArray::Unsupported { class }) => Err(MatError::Variable {
                name: name.into(),
                reason: format!("unsupported class {class}"),
            }),
            None => Err(MatError::Variable {
                name: name.into(),
                reason: "missing".into(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Builds an uncompressed little-endian MAT file holding one 2 × 1 double array.
    fn tiny() -> Vec<u8> {
        let mut f = b"MATLAB 5.0 MAT-file, test".to_vec();
        f.resize(116, b' ');
        f.extend_from_slice(&[0u8; 8]);
        f.extend_from_slice(&[0x00, 0x01]);
        f.extend_from_slice(b"IM");
        let mut body = Vec::new();
        let push = |body: &mut Vec<u8>, ty: u32, data: &[u8]| {
            body.extend_from_slice(&ty.to_le_bytes());
            body.extend_from_slice(&(data.len() as u32).to_le_bytes());
            body.extend_from_slice(data);
            while !body.len().is_multiple_of(8) {
                body.push(0);
            }
        };
        let mut flags = (MX_DOUBLE as u32).to_le_bytes().to_vec();
        flags.extend_from_slice(&[0; 4]);
        push(&mut body, MI_UINT32, &flags);
        let dims: Vec<u8> = [2i32, 1].iter().flat_map(|d| d.to_le_bytes()).collect();
        push(&mut body, MI_INT32, &dims);
        push(&mut body, MI_INT8, b"v");
        let vals: Vec<u8> = [1.5f64, -2.0]
            .iter()
            .flat_map(|d| d.to_le_bytes())
            .collect();
        push(&mut body, MI_DOUBLE, &vals);
        f.extend_from_slice(&MI_MATRIX.to_le_bytes());
        f.extend_from_slice(&(body.len() as u32).to_le_bytes());
        f.extend_from_slice(&body);
        f
    }

    #[test]
    fn reads_a_handmade_file() {
        let m = MatFile::parse(&tiny()).unwrap();
        assert_eq!(m.vector("v").unwrap(), vec![1.5, -2.0]);
        assert!(m.scalar("v").is_err());
        assert!(m.vector("w").is_err());
    }

    #[test]
    fn every_truncation_is_an_error_not_a_panic() {
        let f = tiny();
        for len in 0..128 {
            assert!(matches!(
                MatFile::parse(&f[..len]),
                Err(MatError::NotMat(_))
            ));
        }
        assert!(MatFile::parse(&f[..128]).unwrap().variables.is_empty());
        for len in 129..f.len() {
            assert!(MatFile::parse(&f[..len]).is_err(), "length {len}");
        }
        let mut bad = f.clone();
        bad[126] = b'X';
        assert!(matches!(MatFile::parse(&bad), Err(MatError::NotMat(_))));
    }
}
