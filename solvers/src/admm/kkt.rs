//! The quasi-definite KKT matrix of the ADMM x-update (Stellato et al. 2020, (23)):
//!
//! ```text
//! [ P̃ + σI    C̃ᵀ       ] [x̃]   [σxₖ − q̃      ]
//! [ C̃        −diag(1/ρ) ] [ν] = [zₖ − yₖ/ρ    ]
//! ```
//!
//! factorised by the crate's [`Ldl`] (faer's sparse LDLᵀ with an ordering computed once, or
//! dense), with pivot signs +1 on x and −1 on the rows. Only the dual diagonal depends on ρ:
//! the matrix is refactorised when ρ changes, never otherwise.

use crate::ldl::{Ldl, LdlBackend, PivotRegularization};
use crate::CscMatrix;

use super::data::AdmmData;

/// Pivot regularisation of the factorisation (a safety net: the matrix is quasi-definite).
const REG: PivotRegularization = PivotRegularization {
    epsilon: 1e-13,
    delta: 1e-9,
};

/// Upper-triangle pattern of [P + σI, Cᵀ; C, −diag(1/ρ)] with the static values and the
/// positions of the diagonal entries.
pub(crate) fn assemble(
    p: &CscMatrix,
    ct_rows: &[(usize, usize, f64)],
    n: usize,
    m: usize,
    sigma: f64,
) -> (CscMatrix, Vec<usize>) {
    let dim = n + m;
    let mut rows = Vec::new();
    let mut cols = Vec::new();
    let mut vals = Vec::new();
    for (i, j, v) in p.iter() {
        if i <= j {
            rows.push(i);
            cols.push(j);
            vals.push(v);
        }
    }
    for &(var, row, v) in ct_rows {
        rows.push(var);
        cols.push(n + row);
        vals.push(v);
    }
    for d in 0..dim {
        rows.push(d);
        cols.push(d);
        vals.push(if d < n { sigma } else { 0.0 });
    }
    let upper =
        CscMatrix::from_triplets(dim, dim, &rows, &cols, &vals).expect("KKT entries are in range");
    let diag = (0..dim).map(|j| upper.col_ptr()[j + 1] - 1).collect();
    (upper, diag)
}

/// The ADMM KKT system and its factorisation.
pub(crate) struct AdmmKkt {
    n: usize,
    m: usize,
    values: Vec<f64>,
    diag: Vec<usize>,
    ldl: Ldl,
    /// Whether the factorisation matches the current values.
    pub valid: bool,
    /// Numeric factorisations performed.
    pub factorizations: u32,
}

fn entries_of(data: &AdmmData) -> Vec<(usize, usize, f64)> {
    data.c.iter().map(|(row, var, v)| (var, row, v)).collect()
}

impl AdmmKkt {
    /// Analyses the pattern of `data`'s KKT matrix.
    pub fn new(data: &AdmmData, sigma: f64, backend: LdlBackend) -> Result<Self, String> {
        let (upper, diag) = assemble(&data.p, &entries_of(data), data.n, data.m, sigma);
        let dim = data.n + data.m;
        let signs: Vec<i8> = (0..dim).map(|d| if d < data.n { 1 } else { -1 }).collect();
        let ldl = Ldl::new(&upper, &signs, backend)?;
        Ok(Self {
            n: data.n,
            m: data.m,
            values: upper.values().to_vec(),
            diag,
            ldl,
            valid: false,
            factorizations: 0,
        })
    }

    /// Reloads the static values after a numeric update of `data` (same structure).
    pub fn reload(&mut self, data: &AdmmData, sigma: f64) {
        let (upper, _) = assemble(&data.p, &entries_of(data), data.n, data.m, sigma);
        self.values.copy_from_slice(upper.values());
        self.valid = false;
    }

    /// Writes −1/ρᵢ on the dual diagonal and factors.
    pub fn factorize(&mut self, rho: &[f64]) -> bool {
        for i in 0..self.m {
            self.values[self.diag[self.n + i]] = -1.0 / rho[i];
        }
        self.factorizations += 1;
        self.valid = self.ldl.factorize(&self.values, REG).is_ok();
        self.valid
    }

    /// Solves in place with the last factorisation.
    pub fn solve(&mut self, rhs: &mut [f64]) {
        self.ldl.solve_in_place(rhs);
    }
}
