//! Compression-test files for `cushion material fit`.
//!
//! ```text
//! strain,stress_kpa              or    displacement_mm,force_n
//! 0.00,0.0                             0.0,0.0
//! 0.05,6.9                             2.5,3.97
//! ```
//!
//! Rows are in the order recorded (load and unload cycles allowed). A
//! displacement/force file needs the sample's thickness `L` \[mm\] and
//! loaded area `A` \[mm²\]: `ε = d/L`, `σ = F/A`.

use super::numeric_csv::{parse_numeric_csv, NumericTable};
use super::{field_err, InputError};
use crate::materials::fit::{loading_branch, CurveError, LoadingBranch};

/// Sample geometry for displacement/force files.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleGeometry {
    /// Thickness `L` \[mm\].
    pub thickness_mm: f64,
    /// Loaded area `A` \[mm²\].
    pub area_mm2: f64,
}

/// A compression test as read: strain [-] and stress \[Pa\] per row, with the table.
#[derive(Debug, Clone, PartialEq)]
pub struct CompressionRecord {
    /// Strains [-], in the order recorded.
    pub strain: Vec<f64>,
    /// Stresses \[Pa\].
    pub stress_pa: Vec<f64>,
    /// The columns the values came from: `("strain", "stress_kpa")` or `("displacement_mm", "force_n")`.
    pub columns: (&'static str, &'static str),
    /// The parsed table (lines for error messages).
    pub table: NumericTable,
}

impl CompressionRecord {
    /// The loading branch, a [`CurveError`] mapped to the file, line and column.
    pub fn loading_branch(&self) -> Result<LoadingBranch, InputError> {
        loading_branch(&self.strain, &self.stress_pa).map_err(|e| self.curve_error(e))
    }

    /// Maps a [`CurveError`] of this record to an [`InputError`] naming the
    /// file, the line, the column and the value.
    pub fn curve_error(&self, e: CurveError) -> InputError {
        let (se, ss) = self.columns;
        match e {
            CurveError::NotFinite { index, .. } => self.table.row_error(index, se, e.to_string()),
            CurveError::StrainOutOfRange { index, .. }
            | CurveError::StrainNotIncreasing { index, .. } => {
                self.table.row_error(index, se, e.to_string())
            }
            CurveError::NegativeStress { index, .. }
            | CurveError::StressNotMonotone { index, .. } => {
                self.table.row_error(index, ss, e.to_string())
            }
            other => InputError::Parse {
                file: self.table.file.clone(),
                reason: other.to_string(),
            },
        }
    }
}

/// Parses a compression-test CSV (module docs); `geometry` is required for
/// displacement/force files.
pub fn parse_compression_csv(
    text: &str,
    file: &str,
    geometry: Option<SampleGeometry>,
) -> Result<CompressionRecord, InputError> {
    let table = parse_numeric_csv(text, file)?;
    if let (Some(je), Some(js)) = (table.column("strain"), table.column("stress_kpa")) {
        let strain = table.values(je);
        let stress_pa = finite_si(
            &table,
            js,
            table.values(js).iter().map(|s| s * 1e3).collect(),
        )?;
        return Ok(CompressionRecord {
            strain,
            stress_pa,
            columns: ("strain", "stress_kpa"),
            table,
        });
    }
    if let (Some(jd), Some(jf)) = (table.column("displacement_mm"), table.column("force_n")) {
        let g = geometry.ok_or_else(|| {
            field_err(file, "displacement_mm", "a displacement/force file needs --thickness-mm and --area-mm2 (sample thickness and loaded area)")
        })?;
        for (name, v) in [
            ("--thickness-mm", g.thickness_mm),
            ("--area-mm2", g.area_mm2),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(field_err(
                    file,
                    name,
                    format!("{v} must be a positive number"),
                ));
            }
        }
        let strain = finite_si(
            &table,
            jd,
            table
                .values(jd)
                .iter()
                .map(|d| d / g.thickness_mm)
                .collect(),
        )?;
        let stress_pa = finite_si(
            &table,
            jf,
            table
                .values(jf)
                .iter()
                .map(|f| f / (g.area_mm2 * 1e-6))
                .collect(),
        )?;
        return Ok(CompressionRecord {
            strain,
            stress_pa,
            columns: ("displacement_mm", "force_n"),
            table,
        });
    }
    Err(field_err(
        file,
        "header",
        format!(
            "columns '{}': expected strain,stress_kpa or displacement_mm,force_n",
            table.header.join(",")
        ),
    ))
}

/// `si`, the values of column `j` converted to SI, when every one is
/// finite; a value too large to convert (1e308 kPa) is an error naming its
/// line and column.
fn finite_si(table: &NumericTable, j: usize, si: Vec<f64>) -> Result<Vec<f64>, InputError> {
    match si.iter().position(|v| !v.is_finite()) {
        None => Ok(si),
        Some(i) => Err(table.row_error(
            i,
            &table.header[j],
            format!(
                "value {}: too large to convert to SI units",
                super::show_number(table.rows[i].1[j])
            ),
        )),
    }
}

/// Reads a compression-test CSV file.
pub fn load_compression_csv(
    path: &std::path::Path,
    geometry: Option<SampleGeometry>,
) -> Result<CompressionRecord, InputError> {
    parse_compression_csv(
        &super::read_text(path)?,
        &path.display().to_string(),
        geometry,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converts_displacement_and_force() {
        let g = SampleGeometry {
            thickness_mm: 50.0,
            area_mm2: 10_000.0,
        };
        let r = parse_compression_csv("displacement_mm,force_n\n5,10\n10,30\n", "c.csv", Some(g))
            .unwrap();
        assert_eq!(r.strain, vec![0.1, 0.2]);
        assert!((r.stress_pa[1] - 3000.0).abs() < 1e-9);
        let e = parse_compression_csv("displacement_mm,force_n\n5,10\n", "c.csv", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("--thickness-mm"), "{e}");
        let e = parse_compression_csv("x,y\n5,10\n", "c.csv", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("strain,stress_kpa"), "{e}");
    }

    #[test]
    fn curve_errors_name_line_and_column() {
        let text = "strain,stress_kpa\n0.1,1\n0.2,2\n0.3,-3\n0.4,4\n0.5,5\n";
        let r = parse_compression_csv(text, "c.csv", None).unwrap();
        let e = r.loading_branch().unwrap_err().to_string();
        assert!(
            e.contains("c.csv")
                && e.contains("'stress_kpa'")
                && e.contains("line 4")
                && e.contains("-3"),
            "{e}"
        );
    }
}
