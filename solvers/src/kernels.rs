//! Small dense kernels of the dual active-set factorisation's hot loops (the refinement step
//! of a reused factorisation is two passes over J and two triangular solves with R), each
//! compiled twice: for the baseline target, and for AVX2 with FMA, chosen at run time when
//! the processor has both. The bodies are the same plain loops; under the wider target the
//! compiler vectorises them four lanes wide and fuses each multiply and add.
//!
//! Dot products are summed in sixteen interleaved partial sums, then pairwise: one running
//! sum waits out the latency of every addition, which made `Factor::solve_rt` (dot products of
//! up to a hundred entries, one after another) a fifth of a refinement step on the thesis
//! form. The order of the additions, and with FMA the rounding of each product, differ from a
//! sequential sum by rounding only.

/// Whether the AVX2 + FMA versions run (the answer is cached by the standard library).
#[inline]
fn wide() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[inline(always)]
fn madd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

#[inline(always)]
fn dot_body<const FMA: bool>(a: &[f64], b: &[f64]) -> f64 {
    let len = a.len().min(b.len());
    let (a, b) = (&a[..len], &b[..len]);
    let mut acc = [0.0f64; 16];
    let mut ca = a.chunks_exact(16);
    let mut cb = b.chunks_exact(16);
    for (x, y) in (&mut ca).zip(&mut cb) {
        for l in 0..16 {
            acc[l] = madd::<FMA>(x[l], y[l], acc[l]);
        }
    }
    let mut tail = 0.0;
    for (x, y) in ca.remainder().iter().zip(cb.remainder()) {
        tail = madd::<FMA>(*x, *y, tail);
    }
    let mut width = 8;
    while width > 0 {
        for l in 0..width {
            acc[l] += acc[l + width];
        }
        width /= 2;
    }
    acc[0] + tail
}

#[inline(always)]
fn axpy_body<const FMA: bool>(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (o, &v) in y.iter_mut().zip(x) {
        *o = madd::<FMA>(alpha, v, *o);
    }
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn jt_then_j_body<const FMA: bool>(
    j: &[f64],
    ld: usize,
    nf: usize,
    q: usize,
    g: &[f64],
    r: &[f64],
    d: &mut [f64],
    z: &mut [f64],
) {
    let (g, z) = (&g[..nf], &mut z[..nf]);
    z.iter_mut().for_each(|v| *v = 0.0);
    // Four columns at a time: their dot products with g are four independent sums (a vector
    // register each, four rows a step); then their axpys into z while they are in the
    // first-level cache.
    // J is square: as many whole groups of four columns as of four rows.
    let whole = nf / 4 * 4;
    let mut c = 0;
    while c < whole {
        let cols: [&[f64]; 4] = std::array::from_fn(|t| &j[(c + t) * ld..(c + t) * ld + nf]);
        let mut acc = [[0.0f64; 4]; 4];
        let mut i = 0;
        while i < whole {
            for t in 0..4 {
                for l in 0..4 {
                    acc[t][l] = madd::<FMA>(cols[t][i + l], g[i + l], acc[t][l]);
                }
            }
            i += 4;
        }
        for t in 0..4 {
            let mut s = (acc[t][0] + acc[t][2]) + (acc[t][1] + acc[t][3]);
            for (x, y) in cols[t][whole..].iter().zip(&g[whole..]) {
                s = madd::<FMA>(*x, *y, s);
            }
            d[c + t] = s;
        }
        for t in 0..4 {
            let w = if c + t < q { r[c + t] } else { -d[c + t] };
            if w != 0.0 {
                axpy_body::<FMA>(w, cols[t], z);
            }
        }
        c += 4;
    }
    for c in whole..nf {
        let col = &j[c * ld..c * ld + nf];
        let dc = dot_body::<FMA>(col, g);
        d[c] = dc;
        let w = if c < q { r[c] } else { -dc };
        if w != 0.0 {
            axpy_body::<FMA>(w, col, z);
        }
    }
}

#[inline(always)]
fn rotate_body<const FMA: bool>(c: f64, s: f64, x: &mut [f64], y: &mut [f64]) {
    for (a, b) in x.iter_mut().zip(y.iter_mut()) {
        let (xv, yv) = (*a, *b);
        *a = madd::<FMA>(c, xv, s * yv);
        *b = madd::<FMA>(c, yv, -(s * xv));
    }
}

/// A kernel's public entry point, and its body compiled for AVX2 + FMA, which the entry point
/// runs when the processor has both (`$body::<true>`) instead of the baseline build
/// (`$body::<false>`).
macro_rules! dispatched {
    ($(#[$doc:meta])* fn $name:ident / $wide:ident = $body:ident($($arg:ident: $ty:ty),*) $(-> $ret:ty)?) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        #[allow(clippy::too_many_arguments)]
        fn $wide($($arg: $ty),*) $(-> $ret)? {
            $body::<true>($($arg),*)
        }

        $(#[$doc])*
        #[allow(clippy::too_many_arguments)]
        pub(crate) fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            if wide() {
                // SAFETY: the processor has AVX2 and FMA (checked at run time just above).
                return unsafe { $wide($($arg),*) };
            }
            $body::<false>($($arg),*)
        }
    };
}

dispatched! {
    /// Σ aᵢbᵢ over the common length.
    fn dot / dot_wide = dot_body(a: &[f64], b: &[f64]) -> f64
}

dispatched! {
    /// y ← y + αx over the common length.
    fn axpy / axpy_wide = axpy_body(alpha: f64, x: &[f64], y: &mut [f64])
}

dispatched! {
    /// The plane rotation (x, y) ← (c x + s y, c y − s x) over the common length.
    fn rotate / rotate_wide = rotate_body(c: f64, s: f64, x: &mut [f64], y: &mut [f64])
}

dispatched! {
    /// The two products of a Goldfarb–Idnani step in one pass over J (nf × nf, column-major with
    /// leading dimension `ld`, its first q columns J₁): d = Jᵀg, then z = J₁r − J₂d₂, each
    /// column used for both while it is in cache. `g` and `z` must not overlap (they are
    /// different slices).
    fn jt_then_j / jt_then_j_wide = jt_then_j_body(
        j: &[f64],
        ld: usize,
        nf: usize,
        q: usize,
        g: &[f64],
        r: &[f64],
        d: &mut [f64],
        z: &mut [f64]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            })
            .collect()
    }

    #[test]
    fn dot_and_axpy_match_the_plain_loops_at_every_length() {
        for len in 0..70 {
            let a = data(len, 1);
            let b = data(len + 3, 2);
            let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            let scale: f64 = a.iter().zip(&b).map(|(x, y)| (x * y).abs()).sum();
            for got in [dot(&a, &b), dot_body::<false>(&a, &b)] {
                assert!(
                    (got - plain).abs() <= 1e-15 * scale.max(1e-300) * 4.0,
                    "{len}"
                );
            }
            let mut y = data(len, 3);
            let mut y_plain = y.clone();
            axpy(0.7, &a, &mut y);
            for (o, v) in y_plain.iter_mut().zip(&a) {
                *o += 0.7 * v;
            }
            for (p, q) in y.iter().zip(&y_plain) {
                assert!((p - q).abs() <= 1e-15);
            }
        }
    }

    #[test]
    fn rotate_matches_the_plain_rotation_at_every_length() {
        for len in 0..40 {
            let (c, s) = (0.6, 0.8);
            let (mut x, mut y) = (data(len, 7), data(len, 8));
            let (x0, y0) = (x.clone(), y.clone());
            rotate(c, s, &mut x, &mut y);
            for i in 0..len {
                assert!((x[i] - (c * x0[i] + s * y0[i])).abs() <= 1e-15, "x[{i}]");
                assert!((y[i] - (c * y0[i] - s * x0[i])).abs() <= 1e-15, "y[{i}]");
            }
        }
    }

    #[test]
    fn the_fused_pass_is_the_two_products() {
        for (nf, q, ld) in [(0, 0, 1), (1, 0, 1), (5, 2, 7), (37, 20, 40), (40, 40, 40)] {
            let j = data(ld * nf.max(1), 4);
            let g = data(nf, 5);
            let r = data(q, 6);
            let mut d = vec![f64::NAN; nf];
            let mut z = vec![f64::NAN; nf];
            jt_then_j(&j, ld, nf, q, &g, &r, &mut d, &mut z);
            for c in 0..nf {
                let want: f64 = (0..nf).map(|i| j[c * ld + i] * g[i]).sum();
                assert!((d[c] - want).abs() <= 1e-13, "d[{c}]");
            }
            for i in 0..nf {
                let want: f64 = (0..q).map(|c| j[c * ld + i] * r[c]).sum::<f64>()
                    - (q..nf).map(|c| j[c * ld + i] * d[c]).sum::<f64>();
                assert!((z[i] - want).abs() <= 1e-12, "z[{i}]");
            }
        }
    }
}
