//! The small dense matrices inverse kinematics solves with (a Jacobian is 3 rows per end
//! point by one column per joint): products, transposes, Gauss–Jordan inverses and the
//! Moore–Penrose pseudo-inverse by full-rank factorization (XIII.14–XIII.16).

/// A row-major `rows × cols` matrix of f64.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    /// Row count.
    pub rows: usize,
    /// Column count.
    pub cols: usize,
    /// The entries, row by row.
    pub data: Vec<f64>,
}

/// Below this pivot magnitude (relative to the matrix's largest entry) a row counts as
/// dependent on the others.
const RANK_TOLERANCE: f64 = 1e-10;

impl Matrix {
    /// The zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// The identity of size `n`.
    pub fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n, n);
        (0..n).for_each(|i| m.set(i, i, 1.0));
        m
    }

    /// From rows (all of one length).
    pub fn from_rows(rows: &[Vec<f64>]) -> Self {
        let cols = rows.first().map_or(0, Vec::len);
        Self {
            rows: rows.len(),
            cols,
            data: rows.iter().flatten().copied().collect(),
        }
    }

    /// A column vector.
    pub fn column(v: &[f64]) -> Self {
        Self {
            rows: v.len(),
            cols: 1,
            data: v.to_vec(),
        }
    }

    /// Entry `(r, c)`.
    pub fn get(&self, r: usize, c: usize) -> f64 {
        self.data[r * self.cols + c]
    }

    /// Sets entry `(r, c)`.
    pub fn set(&mut self, r: usize, c: usize, v: f64) {
        self.data[r * self.cols + c] = v;
    }

    /// The transpose.
    pub fn transpose(&self) -> Self {
        let mut t = Self::zeros(self.cols, self.rows);
        for r in 0..self.rows {
            for c in 0..self.cols {
                t.set(c, r, self.get(r, c));
            }
        }
        t
    }

    /// `self · o` (`self.cols == o.rows`).
    pub fn mul(&self, o: &Self) -> Self {
        assert_eq!(self.cols, o.rows, "matrix product of mismatched shapes");
        let mut p = Self::zeros(self.rows, o.cols);
        for r in 0..self.rows {
            for c in 0..o.cols {
                let v = (0..self.cols).map(|k| self.get(r, k) * o.get(k, c)).sum();
                p.set(r, c, v);
            }
        }
        p
    }

    /// `self + s · o`, entry-wise.
    pub fn add_scaled(&self, o: &Self, s: f64) -> Self {
        Self {
            rows: self.rows,
            cols: self.cols,
            data: self
                .data
                .iter()
                .zip(&o.data)
                .map(|(a, b)| a + s * b)
                .collect(),
        }
    }

    /// The inverse of a square matrix by Gauss–Jordan elimination with partial pivoting;
    /// `None` when it is singular.
    pub fn inverse(&self) -> Option<Self> {
        let n = self.rows;
        let mut a = self.clone();
        let mut inv = Self::identity(n);
        let scale = self
            .data
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(1e-300);
        for col in 0..n {
            let pivot =
                (col..n).max_by(|&x, &y| a.get(x, col).abs().total_cmp(&a.get(y, col).abs()))?;
            if a.get(pivot, col).abs() <= RANK_TOLERANCE * scale {
                return None;
            }
            a.swap_rows(col, pivot);
            inv.swap_rows(col, pivot);
            let p = a.get(col, col);
            for c in 0..n {
                a.set(col, c, a.get(col, c) / p);
                inv.set(col, c, inv.get(col, c) / p);
            }
            for r in (0..n).filter(|&r| r != col) {
                let f = a.get(r, col);
                for c in 0..n {
                    a.set(r, c, a.get(r, c) - f * a.get(col, c));
                    inv.set(r, c, inv.get(r, c) - f * inv.get(col, c));
                }
            }
        }
        Some(inv)
    }

    fn swap_rows(&mut self, x: usize, y: usize) {
        for c in 0..self.cols {
            self.data.swap(x * self.cols + c, y * self.cols + c);
        }
    }

    /// The indices of a maximal set of linearly independent rows (the rank is their count),
    /// found by elimination in row order.
    pub fn independent_rows(&self) -> Vec<usize> {
        let scale = self.data.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut basis: Vec<Vec<f64>> = Vec::new();
        let mut kept = Vec::new();
        for r in 0..self.rows {
            // Gram–Schmidt against the rows kept so far.
            let mut v: Vec<f64> = (0..self.cols).map(|c| self.get(r, c)).collect();
            for b in &basis {
                let d: f64 = v.iter().zip(b).map(|(x, y)| x * y).sum();
                v.iter_mut().zip(b).for_each(|(x, y)| *x -= d * y);
            }
            let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n > RANK_TOLERANCE * scale.max(1e-300) {
                basis.push(v.into_iter().map(|x| x / n).collect());
                kept.push(r);
            }
        }
        kept
    }

    /// The rows `rows` of this matrix.
    pub fn select_rows(&self, rows: &[usize]) -> Self {
        let mut m = Self::zeros(rows.len(), self.cols);
        for (i, &r) in rows.iter().enumerate() {
            for c in 0..self.cols {
                m.set(i, c, self.get(r, c));
            }
        }
        m
    }

    /// The Moore–Penrose pseudo-inverse `J†`: for full row rank `Jᵀ(J Jᵀ)⁻¹` (XIII.14),
    /// otherwise by the full-rank factorization `J = J1 J2` with `J2` the independent rows,
    /// `J† = J2ᵀ(J2 J2ᵀ)⁻¹(J1ᵀ J1)⁻¹ J1ᵀ` (XIII.16). The zero matrix's is zero.
    pub fn pseudo_inverse(&self) -> Self {
        let rows = self.independent_rows();
        if rows.is_empty() {
            return Self::zeros(self.cols, self.rows);
        }
        let j2 = self.select_rows(&rows);
        let j2t = j2.transpose();
        // Independent rows: J2 J2ᵀ is invertible by construction.
        let Some(gram_inv) = j2.mul(&j2t).inverse() else {
            return Self::zeros(self.cols, self.rows);
        };
        if rows.len() == self.rows {
            return j2t.mul(&gram_inv);
        }
        let j1 = self.mul(&j2t).mul(&gram_inv);
        let j1t = j1.transpose();
        let Some(j1_gram_inv) = j1t.mul(&j1).inverse() else {
            return Self::zeros(self.cols, self.rows);
        };
        j2t.mul(&gram_inv).mul(&j1_gram_inv).mul(&j1t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pseudo_inverse_satisfies_the_penrose_conditions() {
        let j = Matrix::from_rows(&[
            vec![1.0, 2.0, 3.0],
            vec![2.0, 4.0, 6.0],
            vec![1.0, 0.0, 1.0],
        ]);
        let p = j.pseudo_inverse();
        let close = |a: &Matrix, b: &Matrix| {
            a.data
                .iter()
                .zip(&b.data)
                .all(|(x, y)| (x - y).abs() < 1e-9)
        };
        assert!(close(&j.mul(&p).mul(&j), &j));
        assert!(close(&p.mul(&j).mul(&p), &p));
        let jp = j.mul(&p);
        assert!(close(&jp, &jp.transpose()));
        let pj = p.mul(&j);
        assert!(close(&pj, &pj.transpose()));
        assert_eq!(j.independent_rows(), vec![0, 2]);
    }

    #[test]
    fn singular_matrices_have_no_inverse() {
        assert!(Matrix::from_rows(&[vec![1.0, 2.0], vec![2.0, 4.0]])
            .inverse()
            .is_none());
        let inv = Matrix::from_rows(&[vec![2.0, 0.0], vec![0.0, 4.0]])
            .inverse()
            .unwrap();
        assert_eq!(inv.data, vec![0.5, 0.0, 0.0, 0.25]);
    }
}
