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

use crate::kkt_pattern::KktPattern;
use crate::ldl::{Ldl, LdlBackend, PivotRegularization};

use super::data::AdmmData;

/// Pivot regularisation of the factorisation (a safety net: the matrix is quasi-definite).
const REG: PivotRegularization = PivotRegularization {
    epsilon: 1e-13,
    delta: 1e-9,
};

/// The ADMM KKT system and its factorisation.
pub(crate) struct AdmmKkt {
    n: usize,
    m: usize,
    pattern: KktPattern,
    sigma: f64,
    ldl: Ldl,
    /// Whether the factorisation matches the current values.
    pub valid: bool,
    /// Numeric factorisations performed.
    pub factorizations: u32,
}

impl AdmmKkt {
    /// Analyses the pattern of `data`'s KKT matrix.
    pub fn new(data: &AdmmData, sigma: f64, backend: LdlBackend) -> Result<Self, String> {
        let mut pattern = KktPattern::new(data.p(), &[&data.c]);
        for j in 0..data.n {
            let v = pattern.p_diag()[j] + sigma;
            pattern.set_diag(j, v);
        }
        let dim = data.n + data.m;
        let signs: Vec<i8> = (0..dim).map(|d| if d < data.n { 1 } else { -1 }).collect();
        let ldl = Ldl::new(pattern.upper(), &signs, backend)?;
        Ok(Self {
            n: data.n,
            m: data.m,
            pattern,
            sigma,
            ldl,
            valid: false,
            factorizations: 0,
        })
    }

    /// Scatters the values after a numeric update of `data` (same structure).
    pub fn reload(&mut self, data: &AdmmData, sigma: f64) {
        self.sigma = sigma;
        self.pattern.fill_p(data.p());
        self.pattern.fill_block(0, &data.c);
        self.valid = false;
    }

    /// Writes P's diagonal + σ and −1/ρᵢ on the dual diagonal, and factors.
    pub fn factorize(&mut self, rho: &[f64]) -> bool {
        for j in 0..self.n {
            let v = self.pattern.p_diag()[j] + self.sigma;
            self.pattern.set_diag(j, v);
        }
        for i in 0..self.m {
            self.pattern.set_diag(self.n + i, -1.0 / rho[i]);
        }
        self.factorizations += 1;
        self.valid = self.ldl.factorize(self.pattern.values(), REG).is_ok();
        self.valid
    }

    /// Solves in place with the last factorisation.
    pub fn solve(&mut self, rhs: &mut [f64]) {
        self.ldl.solve_in_place(rhs);
    }
}
