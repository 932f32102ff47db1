//! Small dense matrices of exact expressions.

use crate::algebra::{AlgebraError, Expr};

/// A dense row-major matrix of [`Expr`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Matrix {
    rows: usize,
    columns: usize,
    entries: Vec<Expr>,
}

impl Matrix {
    /// The zero matrix.
    pub fn zeros(rows: usize, columns: usize) -> Matrix {
        Matrix {
            rows,
            columns,
            entries: vec![Expr::zero(); rows * columns],
        }
    }

    /// Builds a matrix from its rows; every row must have the same length.
    pub fn from_rows(rows: Vec<Vec<Expr>>) -> Matrix {
        let columns = rows.first().map_or(0, |r| r.len());
        assert!(rows.iter().all(|r| r.len() == columns), "ragged rows");
        Matrix {
            rows: rows.len(),
            columns,
            entries: rows.into_iter().flatten().collect(),
        }
    }

    /// A column vector.
    pub fn column(entries: Vec<Expr>) -> Matrix {
        Matrix {
            rows: entries.len(),
            columns: 1,
            entries,
        }
    }

    /// Builds a matrix entry by entry.
    pub fn from_fn(rows: usize, columns: usize, mut f: impl FnMut(usize, usize) -> Expr) -> Matrix {
        let mut entries = Vec::with_capacity(rows * columns);
        for i in 0..rows {
            for j in 0..columns {
                entries.push(f(i, j));
            }
        }
        Matrix {
            rows,
            columns,
            entries,
        }
    }

    /// Builds a matrix entry by entry with a fallible function; the first
    /// error is returned.
    pub fn try_from_fn<E>(
        rows: usize,
        columns: usize,
        mut f: impl FnMut(usize, usize) -> Result<Expr, E>,
    ) -> Result<Matrix, E> {
        let mut entries = Vec::with_capacity(rows * columns);
        for i in 0..rows {
            for j in 0..columns {
                entries.push(f(i, j)?);
            }
        }
        Ok(Matrix {
            rows,
            columns,
            entries,
        })
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// The entry at row `i`, column `j`.
    pub fn get(&self, i: usize, j: usize) -> &Expr {
        &self.entries[i * self.columns + j]
    }

    /// Sets the entry at row `i`, column `j`.
    pub fn set(&mut self, i: usize, j: usize, value: Expr) {
        self.entries[i * self.columns + j] = value;
    }

    /// The transpose.
    pub fn transpose(&self) -> Matrix {
        Matrix::from_fn(self.columns, self.rows, |i, j| self.get(j, i).clone())
    }

    /// The matrix product; the inner dimensions must agree.
    pub fn mul(&self, other: &Matrix) -> Matrix {
        assert_eq!(self.columns, other.rows, "matrix product dimensions");
        Matrix::from_fn(self.rows, other.columns, |i, j| {
            let mut sum = Expr::zero();
            for k in 0..self.columns {
                let a = self.get(i, k);
                let b = other.get(k, j);
                if !a.is_zero() && !b.is_zero() {
                    sum = &sum + &(a * b);
                }
            }
            sum
        })
    }

    /// The entrywise sum.
    pub fn add(&self, other: &Matrix) -> Matrix {
        assert_eq!((self.rows, self.columns), (other.rows, other.columns));
        Matrix::from_fn(self.rows, self.columns, |i, j| {
            self.get(i, j) + other.get(i, j)
        })
    }

    /// The entrywise difference.
    pub fn sub(&self, other: &Matrix) -> Matrix {
        assert_eq!((self.rows, self.columns), (other.rows, other.columns));
        Matrix::from_fn(self.rows, self.columns, |i, j| {
            self.get(i, j) - other.get(i, j)
        })
    }

    /// Applies a function to every entry.
    pub fn map(&self, f: impl Fn(&Expr) -> Expr) -> Matrix {
        Matrix::from_fn(self.rows, self.columns, |i, j| f(self.get(i, j)))
    }

    /// Applies a fallible function to every entry.
    pub fn try_map(
        &self,
        f: impl Fn(&Expr) -> Result<Expr, AlgebraError>,
    ) -> Result<Matrix, AlgebraError> {
        let entries = self.entries.iter().map(f).collect::<Result<Vec<_>, _>>()?;
        Ok(Matrix {
            rows: self.rows,
            columns: self.columns,
            entries,
        })
    }

    /// The submatrix of the given rows and columns.
    pub fn select(&self, rows: &[usize], columns: &[usize]) -> Matrix {
        Matrix::from_fn(rows.len(), columns.len(), |i, j| {
            self.get(rows[i], columns[j]).clone()
        })
    }

    /// Whether every entry is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.entries.iter().all(Expr::is_zero)
    }

    /// The entries in row-major order.
    pub fn entries(&self) -> &[Expr] {
        &self.entries
    }

    /// Whether the matrix equals its transpose exactly.
    pub fn is_symmetric(&self) -> bool {
        self.rows == self.columns && self.equals(&self.transpose())
    }

    /// Exact entrywise equality.
    pub fn equals(&self, other: &Matrix) -> bool {
        (self.rows, self.columns) == (other.rows, other.columns)
            && self
                .entries
                .iter()
                .zip(&other.entries)
                .all(|(a, b)| a.equals(b))
    }

    /// The determinant, by cofactor expansion along the first row (exact, for
    /// the small matrices of this model).
    pub fn determinant(&self) -> Expr {
        assert_eq!(
            self.rows, self.columns,
            "determinant of a non-square matrix"
        );
        match self.rows {
            0 => Expr::one(),
            1 => self.get(0, 0).clone(),
            2 => &(self.get(0, 0) * self.get(1, 1)) - &(self.get(0, 1) * self.get(1, 0)),
            n => {
                let mut sum = Expr::zero();
                for j in 0..n {
                    let a = self.get(0, j);
                    if a.is_zero() {
                        continue;
                    }
                    let rows: Vec<usize> = (1..n).collect();
                    let columns: Vec<usize> = (0..n).filter(|&c| c != j).collect();
                    let minor = self.select(&rows, &columns).determinant();
                    let term = a * &minor;
                    sum = if j % 2 == 0 {
                        &sum + &term
                    } else {
                        &sum - &term
                    };
                }
                sum
            }
        }
    }

    /// Solves `self · X = rhs` exactly by Gauss–Jordan elimination, choosing as
    /// pivot the first entry that is exactly nonzero.
    pub fn solve(&self, rhs: &Matrix) -> Result<Matrix, AlgebraError> {
        assert_eq!(self.rows, self.columns, "solve needs a square matrix");
        assert_eq!(self.rows, rhs.rows, "solve: right-hand side rows");
        let n = self.rows;
        let mut a = self.clone();
        let mut b = rhs.clone();
        for column in 0..n {
            let pivot_row = (column..n)
                .find(|&r| !a.get(r, column).is_zero())
                .ok_or_else(|| {
                    AlgebraError::SingularSystem(format!("no pivot in column {column}"))
                })?;
            if pivot_row != column {
                for j in 0..n {
                    let t = a.get(column, j).clone();
                    a.set(column, j, a.get(pivot_row, j).clone());
                    a.set(pivot_row, j, t);
                }
                for j in 0..b.columns {
                    let t = b.get(column, j).clone();
                    b.set(column, j, b.get(pivot_row, j).clone());
                    b.set(pivot_row, j, t);
                }
            }
            let inverse_pivot = a.get(column, column).inverse()?;
            for j in 0..n {
                a.set(column, j, a.get(column, j) * &inverse_pivot);
            }
            for j in 0..b.columns {
                b.set(column, j, b.get(column, j) * &inverse_pivot);
            }
            for r in 0..n {
                if r == column {
                    continue;
                }
                let factor = a.get(r, column).clone();
                if factor.is_zero() {
                    continue;
                }
                for j in 0..n {
                    a.set(r, j, a.get(r, j) - &(&factor * a.get(column, j)));
                }
                for j in 0..b.columns {
                    b.set(r, j, b.get(r, j) - &(&factor * b.get(column, j)));
                }
            }
        }
        Ok(b)
    }
}
