//! Reader for the reference simulation's trajectory rows (JEOD logs, see `tests/data/README.md`).
//!
//! Header names carry units in braces (`... {m}`); values are space-padded. Columns are looked up
//! by the variable name without the unit.

use crate::math::{Mat3, Vec3};
use std::path::Path;

#[derive(Debug, thiserror::Error)]
pub enum RefDataError {
    #[error("{path}: {source}")]
    Csv { path: String, source: csv::Error },
    #[error("{path}: line {line}: column '{column}': cannot parse '{text}' as a number")]
    Number {
        path: String,
        line: usize,
        column: String,
        text: String,
    },
    #[error("{path}: no column named '{0}'", path = .1)]
    MissingColumn(String, String),
    #[error("{path}: cannot read: {message}")]
    Read { path: String, message: String },
}

/// Rows of a reference CSV file.
#[derive(Debug, Clone)]
pub struct RefRows {
    pub source: String,
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl RefRows {
    pub fn load(path: &Path) -> Result<Self, RefDataError> {
        let p = path.display().to_string();
        // Regular files only, bounded (a comparison file of /dev/zero must not read forever).
        let bytes = crate::limits::read_regular_file(path, crate::limits::MAX_DATA_FILE_BYTES)
            .map_err(|e| RefDataError::Read {
                path: p.clone(),
                message: e.to_string(),
            })?;
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(&bytes[..]);
        let names: Vec<String> = rdr
            .headers()
            .map_err(|e| RefDataError::Csv {
                path: p.clone(),
                source: e,
            })?
            .iter()
            .map(|h| h.split(" {").next().unwrap_or(h).trim().to_string())
            .collect();
        let mut rows = Vec::new();
        for (i, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| RefDataError::Csv {
                path: p.clone(),
                source: e,
            })?;
            let mut row = Vec::with_capacity(rec.len());
            for (j, f) in rec.iter().enumerate() {
                let v: f64 = f.parse().map_err(|_| RefDataError::Number {
                    path: p.clone(),
                    line: i + 2,
                    column: names.get(j).cloned().unwrap_or_default(),
                    text: f.to_string(),
                })?;
                row.push(v);
            }
            rows.push(row);
        }
        Ok(Self {
            source: p,
            names,
            rows,
        })
    }

    pub fn index(&self, name: &str) -> Result<usize, RefDataError> {
        self.names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| RefDataError::MissingColumn(name.to_string(), self.source.clone()))
    }

    pub fn column(&self, name: &str) -> Result<Vec<f64>, RefDataError> {
        let j = self.index(name)?;
        Ok(self.rows.iter().map(|r| r[j]).collect())
    }

    /// `prefix[0..3]` as a vector for row `i`, e.g. `...trans.position`.
    pub fn vec3(&self, i: usize, prefix: &str) -> Result<Vec3, RefDataError> {
        let mut v = Vec3::zeros();
        for k in 0..3 {
            v[k] = self.rows[i][self.index(&format!("{prefix}[{k}]"))?];
        }
        Ok(v)
    }

    /// `prefix[r][c]` as a matrix for row `i`.
    pub fn mat3(&self, i: usize, prefix: &str) -> Result<Mat3, RefDataError> {
        let mut m = Mat3::zeros();
        for r in 0..3 {
            for c in 0..3 {
                m[(r, c)] = self.rows[i][self.index(&format!("{prefix}[{r}][{c}]"))?];
            }
        }
        Ok(m)
    }

    pub fn times(&self) -> Result<Vec<f64>, RefDataError> {
        self.column("sys.exec.out.time")
    }
}

/// Panicking accessors for unit tests, which want a failed lookup to name the column.
#[cfg(test)]
impl RefRows {
    /// A file of `tests/data/`.
    pub(crate) fn test_file(name: &str) -> Self {
        Self::load(&test_data_dir().join(name)).unwrap_or_else(|e| panic!("{e}"))
    }
    pub(crate) fn get_in(&self, row: &[f64], name: &str) -> f64 {
        row[self.index(name).unwrap_or_else(|e| panic!("{e}"))]
    }
    pub(crate) fn get(&self, row: usize, name: &str) -> f64 {
        self.get_in(&self.rows[row], name)
    }
    pub(crate) fn vec(&self, row: usize, prefix: &str) -> Vec3 {
        Vec3::from_fn(|i, _| self.get(row, &format!("{prefix}[{i}]")))
    }
    pub(crate) fn mat_in(&self, row: &[f64], prefix: &str) -> Mat3 {
        Mat3::from_fn(|i, j| self.get_in(row, &format!("{prefix}[{i}][{j}]")))
    }
    pub(crate) fn mat(&self, row: usize, prefix: &str) -> Mat3 {
        self.mat_in(&self.rows[row], prefix)
    }
}

/// Column prefixes of the reference body state.
pub mod jeod {
    pub const POS: &str = "vehicle.dyn_body.composite_body.state.trans.position";
    pub const VEL: &str = "vehicle.dyn_body.composite_body.state.trans.velocity";
    pub const ANG_VEL: &str = "vehicle.dyn_body.composite_body.state.rot.ang_vel_this";
    pub const T_PARENT: &str = "vehicle.dyn_body.composite_body.state.rot.T_parent_this";
    pub const ACCEL: &str = "vehicle.dyn_body.derivs.trans_accel";
    pub const NON_GRAV: &str = "vehicle.dyn_body.derivs.non_grav_accel";
    pub const T_PFIX: &str = "earth.planet.pfix.state.rot.T_parent_this";
}

/// Directory of the project's test data (reference rows), for tests and the verify command.
pub fn test_data_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("data")
}
