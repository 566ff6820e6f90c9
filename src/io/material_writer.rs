//! Writing a material back to the TOML format of [`super::material_file`]
//! (stresses in kPa), so a fitted, converted or calibrated material can go
//! straight into a `--materials` folder.

use crate::materials::{Material, StressStrainLaw};

fn q(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// A float as TOML: shortest round-trip form, always with a decimal point or exponent.
fn num(v: f64) -> String {
    let s = format!("{v}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("nan") {
        s
    } else {
        format!("{s}.0")
    }
}

fn list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
    )
}

/// The material file text of `m`, preceded by `comment` lines (each
/// written as `# line`).
pub fn material_toml(m: &Material, comment: &[String]) -> String {
    let mut s = String::new();
    for c in comment {
        for line in c.lines() {
            s.push_str(&format!("# {line}\n"));
        }
    }
    s.push_str(&format!("name = {}\n", q(&m.name)));
    s.push_str(&format!("description = {}\n", q(&m.description)));
    s.push_str(&format!("density_kg_m3 = {}\n", num(m.density_kg_m3)));
    s.push_str(&format!("viscosity_pa_s = {}\n", num(m.viscosity_pa_s)));
    s.push_str(&format!("source = {}\n", q(m.source.as_str())));
    s.push_str(&format!("reference = {}\n\n[law]\n", q(&m.reference)));
    match &m.law {
        StressStrainLaw::Analytic(a) => {
            s.push_str("kind = \"analytic\"\n");
            s.push_str(&format!("a_m_kpa = {}\n", num(a.a_m_pa / 1e3)));
            s.push_str(&format!("e_kpa = {}\n", num(a.e_pa / 1e3)));
            s.push_str(&format!("m = {}\n", num(a.m)));
            s.push_str(&format!("b_kpa = {}\n", num(a.b_pa / 1e3)));
            s.push_str(&format!("n = {}\n", num(a.n)));
        }
        StressStrainLaw::Tabulated(t) => {
            s.push_str("kind = \"tabulated\"\n");
            s.push_str(&format!("strain = {}\n", list(t.strains())));
            let kpa: Vec<f64> = t.stresses_pa().iter().map(|v| v / 1e3).collect();
            s.push_str(&format!("stress_kpa = {}\n", list(&kpa)));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::material_file::parse_material;

    #[test]
    fn every_embedded_material_round_trips() {
        for m in crate::io::defaults::embedded_library().materials() {
            let mut m = m.clone();
            m.reference = "a \"quoted\" reference\nwith a newline".into();
            let text = material_toml(&m, &["written by a test".into()]);
            let back = parse_material(&text, "rt.toml").unwrap();
            // kPa → Pa conversions may move the last bit.
            assert_eq!(back.name, m.name);
            assert_eq!(back.reference, m.reference);
            assert_eq!(back.source, m.source);
            for k in 1..95 {
                let e = k as f64 / 100.0;
                assert!(
                    (back.law.stress(e) / m.law.stress(e) - 1.0).abs() < 1e-12,
                    "{} at {e}",
                    m.name
                );
            }
        }
    }
}
