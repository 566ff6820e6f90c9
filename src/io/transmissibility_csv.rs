//! Measured seat transmissibility for `cushion calibrate`:
//! `f_hz,modulus[,phase_deg][,coherence]`, the pelvis (or seat-pad)
//! acceleration over the floor (seat-base) acceleration, as ISO 10326-1
//! measures it (`cushion vibration --write-transmissibility` writes this
//! format from a seat/floor pair). A coherence must lie in
//! [`COHERENCE`] (0 to 1). Other columns are ignored.

use super::limits::COHERENCE;
use super::numeric_csv::parse_numeric_csv;
use super::{field_err, InputError};
use crate::calibrate::MeasuredTransmissibility;

/// Parses a transmissibility CSV; `file` names it in errors. Frequencies
/// positive and strictly increasing, moduli non-negative, at least 3 rows
/// (after dropping, with `min_coherence`, the rows whose `coherence` column
/// is below it; the column must then exist).
pub fn parse_transmissibility_csv(
    text: &str,
    file: &str,
    min_coherence: Option<f64>,
) -> Result<MeasuredTransmissibility, InputError> {
    let mut t = parse_numeric_csv(text, file)?;
    if let Some(jc) = t.column("coherence") {
        for (line, row) in &t.rows {
            COHERENCE.check(file, &format!("line {line}, coherence"), row[jc])?;
        }
    }
    if let Some(c) = min_coherence {
        let jc = t.column("coherence").ok_or_else(|| {
            field_err(
                file,
                "coherence",
                "a minimum coherence was asked for but the file has no coherence column",
            )
        })?;
        t.rows.retain(|r| r.1[jc] >= c);
    }
    let jf = t.column("f_hz").ok_or_else(|| {
        field_err(
            file,
            "f_hz",
            format!("missing column (header: {})", t.header.join(",")),
        )
    })?;
    let jm = t.column("modulus").ok_or_else(|| {
        field_err(
            file,
            "modulus",
            format!("missing column (header: {})", t.header.join(",")),
        )
    })?;
    let jp = t.column("phase_deg");
    let f = t.values(jf);
    let m = t.values(jm);
    if f.len() < 3 {
        return Err(field_err(
            file,
            "f_hz",
            format!("{} rows; at least 3 are needed", f.len()),
        ));
    }
    for i in 0..f.len() {
        if f[i] <= 0.0 {
            return Err(t.row_error(
                i,
                "f_hz",
                format!("value {}: frequency must be positive", f[i]),
            ));
        }
        if i > 0 && f[i] <= f[i - 1] {
            return Err(t.row_error(
                i,
                "f_hz",
                format!(
                    "value {}: frequency must increase (previous {})",
                    f[i],
                    f[i - 1]
                ),
            ));
        }
        if m[i] < 0.0 {
            return Err(t.row_error(
                i,
                "modulus",
                format!("value {}: modulus must not be negative", m[i]),
            ));
        }
    }
    Ok(MeasuredTransmissibility {
        f_hz: f,
        modulus: m,
        phase_deg: jp.map(|j| t.values(j)),
    })
}

/// Reads a transmissibility file.
pub fn load_transmissibility_csv(
    path: &std::path::Path,
    min_coherence: Option<f64>,
) -> Result<MeasuredTransmissibility, InputError> {
    parse_transmissibility_csv(
        &super::read_text(path)?,
        &path.display().to_string(),
        min_coherence,
    )
}

/// Writes `f_hz,modulus,phase_deg` CSV text.
pub fn transmissibility_csv(t: &MeasuredTransmissibility) -> String {
    let mut s = String::from(if t.phase_deg.is_some() {
        "f_hz,modulus,phase_deg\n"
    } else {
        "f_hz,modulus\n"
    });
    for i in 0..t.f_hz.len() {
        match &t.phase_deg {
            Some(p) => s.push_str(&format!("{},{},{}\n", t.f_hz[i], t.modulus[i], p[i])),
            None => s.push_str(&format!("{},{}\n", t.f_hz[i], t.modulus[i])),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_refuses() {
        let t = parse_transmissibility_csv(
            "f_hz,modulus,phase_deg\n1,1.1,-5\n2,1.5,-20\n3,1.2,-60\n",
            "h.csv",
            None,
        )
        .unwrap();
        assert_eq!(t.phase_deg.as_ref().unwrap()[2], -60.0);
        let e = parse_transmissibility_csv("f_hz,modulus\n1,1\n1,2\n3,1\n", "h.csv", None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("h.csv")
                && e.contains("'f_hz'")
                && e.contains("line 3")
                && e.contains("increase"),
            "{e}"
        );
        let e = parse_transmissibility_csv("f_hz,modulus\n1,1\n2,-2\n3,1\n", "h.csv", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("'modulus'") && e.contains("-2"), "{e}");
        // A coherence outside 0…1 (1e20) is refused, naming line and column.
        let e = parse_transmissibility_csv(
            "f_hz,modulus,coherence\n1,1,0.9\n2,1,1e20\n3,1,0.9\n",
            "h.csv",
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("h.csv") && e.contains("'line 3, coherence'") && e.contains("value 1e20"),
            "{e}"
        );
        let c = "f_hz,modulus,phase_deg,coherence\n1,1,0,0.99\n2,1,0,0.5\n3,1,0,0.95\n4,1,0,0.97\n";
        assert_eq!(
            parse_transmissibility_csv(c, "h.csv", Some(0.9))
                .unwrap()
                .f_hz,
            vec![1.0, 3.0, 4.0]
        );
        let e = parse_transmissibility_csv("f_hz,modulus\n1,1\n2,1\n3,1\n", "h.csv", Some(0.9))
            .unwrap_err()
            .to_string();
        assert!(e.contains("'coherence'"), "{e}");
    }
}
