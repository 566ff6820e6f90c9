//! The physical ranges of every number in the project's input files, one
//! [`Range`] per field, each with the reason for its bounds. `docs/inputs.md`
//! shows the same table (a unit test keeps the two in step), and
//! [`TABLE`] lists them all.

use super::range::Range;

// ------------------------------------------------------------------ designs

/// Base thickness of a cushion layer, per column \[mm\].
pub const LAYER_THICKNESS_MM: Range = Range::closed(
    1.0,
    300.0,
    "mm",
    "a layer thinner than 1 mm is a coating, not a foam layer (its stiffness A·σ'(ε)/L and dashpot ηA/L grow without bound as L → 0), and no seat cushion is thicker than 300 mm",
    "thicknesses are in mm: 40 means 4 cm",
);
/// Most layers a design may have.
pub const MAX_LAYERS: usize = 2;

// ---------------------------------------------------------------- materials

/// Material density `ρ` \[kg/m³\].
pub const DENSITY_KG_M3: Range = Range::closed(
    5.0,
    2000.0,
    "kg/m³",
    "the lightest flexible foams weigh about 10 kg/m³, and solid elastomers and gels stay below 2000 kg/m³",
    "",
);
/// Material viscosity `η` [Pa s].
pub const VISCOSITY_PA_S: Range = Range::above(
    0.0,
    1e6,
    "Pa s",
    "the dashpot of a 40 mm column is c = ηA/L; 1e6 Pa s makes it 14 kN s/m, an order above critical damping of the pelvis on its tissue",
    "the reference foams have 2000 Pa s",
);
/// Plateau stress `A_m` of the analytic law \[kPa\].
pub const PLATEAU_KPA: Range = Range::above(
    0.0,
    1e4,
    "kPa",
    "flexible foams plateau at 1–100 kPa; 10 MPa is a solid rubber",
    "stresses are in kPa",
);
/// Initial modulus `E` of the analytic law \[kPa\].
pub const MODULUS_KPA: Range = Range::above(
    0.0,
    1e5,
    "kPa",
    "flexible foams have E of 10–1000 kPa; 100 MPa is a hard elastomer",
    "stresses are in kPa",
);
/// Densification coefficient `B` of the analytic law \[kPa\].
pub const DENSIFICATION_KPA: Range = Range::above(
    0.0,
    1e4,
    "kPa",
    "B(ε/(1−ε))^n is the densification stress; B above 10 MPa is no foam",
    "stresses are in kPa",
);
/// Plateau softening exponent `m` of the analytic law.
pub const PLATEAU_EXPONENT_M: Range = Range::closed(
    0.0,
    20.0,
    "",
    "(1−ε)^m shapes the plateau; beyond m = 20 the plateau vanishes within a few percent of strain",
    "",
);
/// Densification exponent `n` of the analytic law.
pub const DENSIFICATION_EXPONENT_N: Range = Range::above(
    0.0,
    20.0,
    "",
    "(ε/(1−ε))^n rises from densification; n beyond 20 is a step, not a foam",
    "",
);
/// A tabulated compressive strain.
pub const TABLE_STRAIN: Range = Range::below(
    0.0,
    1.0,
    "",
    "engineering compressive strain: 1 would compress the foam to zero thickness",
    "strain is a fraction: 0.5 means half the thickness",
);
/// A tabulated stress \[kPa\].
pub const TABLE_STRESS_KPA: Range = Range::closed(
    0.0,
    1e5,
    "kPa",
    "100 MPa exceeds the compressive stress of any foam or gel",
    "stresses are in kPa",
);
/// Fewest and most points of a tabulated law.
pub const TABLE_POINTS: (usize, usize) = (2, 1000);

// ----------------------------------------------------------------- occupant

/// Seated mass `m_s` \[kg\].
pub const SEATED_MASS_KG: Range = Range::closed(
    20.0,
    250.0,
    "kg",
    "from a child to the heaviest adult seat occupants; far beyond it the foams pass strain 1 (a 5000 kg occupant compresses the reference foams to 1.5)",
    "the reference occupant has 51.6 kg",
);
/// Fraction of the seated mass above the loaded strip.
pub const STRIP_FRACTION: Range = Range::closed(
    0.05,
    1.0,
    "",
    "the share of the seated mass carried by the loaded strip (paper: 0.6); below 5 % the strip carries almost nothing and the masses M_Is1, M_Is2 vanish",
    "the paper uses 0.6",
);
/// Mass ratio `M_Is1 / M_Is2`.
pub const MASS_RATIO: Range = Range::closed(
    0.1,
    100.0,
    "",
    "the upper body is several times heavier than the pelvis (paper: 7.6)",
    "",
);
/// Natural frequency `f_n` of the upper body on the pelvis \[Hz\].
pub const UPPER_BODY_FN_HZ: Range = Range::closed(
    0.5,
    50.0,
    "Hz",
    "the seated body's vertical resonance lies at 4–6 Hz (paper: 5 Hz)",
    "",
);
/// Damping ratio `ζ` of the upper body on the pelvis.
pub const UPPER_BODY_ZETA: Range = Range::closed(
    0.01,
    2.0,
    "",
    "body tissue is neither undamped nor far past critical damping (paper: 0.475)",
    "",
);
/// Lateral column pitch \[mm\].
pub const COLUMN_PITCH_MM: Range = Range::closed(
    1.0,
    50.0,
    "mm",
    "13 columns span the half width of the pelvis, 156 mm at 12 mm",
    "",
);
/// Fore-aft depth of a column \[mm\].
pub const COLUMN_DEPTH_MM: Range = Range::closed(
    5.0,
    200.0,
    "mm",
    "the loaded strip under the ischial tuberosities is some 50 mm deep (paper: 48 mm)",
    "",
);
/// Tissue exponent `r` of eq. (2).
pub const TISSUE_EXPONENT_R: Range = Range::closed(
    0.01,
    10.0,
    "",
    "the exponent of (1 − s)^(−r) (paper: 0.4)",
    "",
);
/// Tissue damping `c` of eq. (3) [N s/m].
pub const TISSUE_DAMPING_NS_PER_M: Range = Range::above(
    0.0,
    1e4,
    "N s/m",
    "paper: 50 N s/m per column; 1e4 N s/m is an order above critical damping of the pelvis on its tissue",
    "",
);
/// Unloaded tissue thickness `T_i⁰` \[mm\].
pub const TISSUE_THICKNESS_MM: Range = Range::closed(
    1.0,
    150.0,
    "mm",
    "the soft tissue under the pelvis is 10–60 mm thick (reference 13–58 mm)",
    "lengths are in mm",
);
/// Unloaded clearance `D_i⁰` between tissue and seat plate \[mm\].
pub const CLEARANCE_MM: Range = Range::closed(
    0.0,
    150.0,
    "mm",
    "the buttock contour rises at most about the half strip's width (156 mm) above its lowest point",
    "lengths are in mm; the reference rises from 0 to 22 mm",
);
/// Tissue force constant `F0_i` \[N\].
pub const TISSUE_F0_N: Range = Range::above(
    0.0,
    1e4,
    "N",
    "F0 scales eq. (2); the reference has 10 and 50 N",
    "",
);
/// Fewest and most tissue columns.
pub const OCCUPANT_COLUMNS: (usize, usize) = (1, 100);

// ------------------------------------------------------------------ surfaces

/// Cell pitch of a surface grid \[mm\].
pub const CELL_PITCH_MM: Range = Range::closed(
    1.0,
    100.0,
    "mm",
    "a pressure mat's sensels are 5–30 mm apart; 100 mm cells no longer resolve the tuberosities",
    "the reference surface uses 12 mm",
);
/// Seat-pan width and depth, and positions on the seat pan \[mm\].
pub const SEAT_SIZE_MM: Range = Range::closed(
    0.0,
    2000.0,
    "mm",
    "a seat pan is some 400–600 mm wide and deep; 2 m covers a bench",
    "lengths are in mm",
);
/// Share of the seated mass carried by a surface.
pub const LOAD_FRACTION: Range = Range::closed(
    0.05,
    1.0,
    "",
    "the share of the seated mass the surface carries: 1 for a whole seat pan",
    "a seat pan carries the whole seated mass: 1",
);
/// A radius or half width of the body shape \[mm\].
pub const SHAPE_RADIUS_MM: Range = Range::closed(
    1.0,
    2000.0,
    "mm",
    "a curvature radius or half width of the buttocks or thighs",
    "lengths are in mm",
);
// --------------------------------------------------------------- recordings

/// Sensel spacing of a pressure-mat recording \[mm\].
pub const SENSEL_SPACING_MM: Range = Range::closed(
    1.0,
    100.0,
    "mm",
    "seat mats space their sensels 5–30 mm apart (Tekscan 5.08 mm, XSENSOR 12.7 mm); the model's cells are 1–100 mm",
    "give the spacing with its unit in a Tekscan header (0.508 cm), in mm in a CSV sidecar or flag",
);
/// A recorded sensel pressure, converted to kPa.
pub const RECORDED_PRESSURE_KPA: Range = Range::closed(
    0.0,
    5000.0,
    "kPa",
    "a mat reads contact pressure: never negative, and no pressure-mapping sensor reads above 5 MPa (seat mats saturate near 30–70 kPa)",
    "check the unit: a map in Pa read as kPa is a thousand times too high",
);
/// Time between the frames of a recording \[s\].
pub const SECONDS_PER_FRAME: Range = Range::above(
    0.0,
    3600.0,
    "s",
    "mats record at 0.01–10 s per frame; one frame an hour is no recording",
    "",
);

/// Tissue-law scale per area `f0 = F0/A` \[kPa\].
pub const TISSUE_F0_KPA: Range = Range::above(
    0.0,
    1e4,
    "kPa",
    "F0 per unit area; the reference strip has 17.4 kPa (10 N on 5.76 cm²) and 86.8 kPa under the tuberosities",
    "",
);
/// Tissue damping per area \[kPa s/m\].
pub const TISSUE_DAMPING_KPA_S_PER_M: Range = Range::above(
    0.0,
    1e5,
    "kPa s/m",
    "the reference strip has 86.8 kPa s/m (50 N s/m per 5.76 cm² column)",
    "",
);

// -------------------------------------------------- apparent-mass parameters

/// A mass m1, m2 or m3 of the apparent-mass model \[kg\].
pub const BODY_MASS_KG: Range = Range::above(
    0.0,
    250.0,
    "kg",
    "a part of a seated person's mass (Table 1: 6–46 kg)",
    "",
);
/// A stiffness `K_b` or `K_f` \[N/m\].
pub const BODY_STIFFNESS_N_PER_M: Range = Range::closed(
    0.0,
    1e8,
    "N/m",
    "1e8 N/m puts even a 1 kg mass at 1.6 kHz, far beyond any body mode (Table 1: ≤ 5.7e4 N/m)",
    "",
);
/// A damping coefficient `C_b` or `C_f` [N s/m].
pub const BODY_DAMPING_NS_PER_M: Range = Range::closed(
    0.0,
    1e6,
    "N s/m",
    "Table 1's largest value is 9e4 N s/m; beyond 1e6 the mass is welded to the seat",
    "",
);

// ------------------------------------------------ measured apparent mass CSV

/// A frequency of measured apparent-mass data \[Hz\].
pub const MEASURED_FREQUENCY_HZ: Range = Range::closed(
    0.0,
    1000.0,
    "Hz",
    "apparent mass is measured from 0.25 to 20 Hz; whole-body vibration ends well below 1 kHz",
    "",
);
/// A measured modulus `|M|` \[kg\].
pub const MEASURED_MODULUS_KG: Range = Range::closed(
    0.0,
    1e4,
    "kg",
    "|M| peaks at about twice the static mass; 10 t is no seated body",
    "",
);
/// A measured phase \[deg\].
pub const MEASURED_PHASE_DEG: Range =
    Range::closed(-360.0, 360.0, "deg", "a phase angle in degrees", "");

/// The coherence of a measured transmissibility (dimensionless).
pub const COHERENCE: Range = Range::closed(
    0.0,
    1.0,
    "",
    "the ordinary coherence γ² = |Gxy|²/(Gxx Gyy) lies between 0 and 1",
    "",
);

// ------------------------------------------------------- PSD / record CSVs

/// A frequency of a user PSD \[Hz\].
pub const PSD_FREQUENCY_HZ: Range = Range::closed(
    0.0,
    1e4,
    "Hz",
    "seat vibration is weighted up to 400 Hz (ISO 2631-1); 10 kHz bounds every sensible table",
    "",
);
/// A PSD value [(m/s²)²/Hz].
pub const PSD_M2S4_PER_HZ: Range = Range::closed(
    0.0,
    1e4,
    "(m/s²)²/Hz",
    "ISO 7096 spectra peak below 5 (m/s²)²/Hz; 1e4 over 1 Hz is 100 m/s² r.m.s. (10 g)",
    "the PSD column is in (m/s²)²/Hz, not (m/s²)",
);
/// A sample time of a measured record \[s\].
pub const RECORD_TIME_S: Range = Range::closed(-1e6, 1e6, "s", "a record of at most 11 days", "");
/// The sample interval of a measured record \[s\].
pub const RECORD_INTERVAL_S: Range = Range::closed(
    1e-5,
    0.005,
    "s",
    "the weightings reach f2 = 100 Hz, so the record needs at least 200 Hz sampling; above 100 kHz the integration would take millions of steps per second",
    "",
);
/// A measured floor acceleration \[m/s²\].
pub const RECORD_ACCEL_MS2: Range = Range::closed(
    -1000.0,
    1000.0,
    "m/s²",
    "±100 g; whole-body vibration stays below 10 m/s²",
    "accelerations are in m/s², not g",
);
/// Most rows of a measured record (≈ 14 h at 200 Hz).
pub const MAX_RECORD_SAMPLES: usize = 10_000_000;

/// Every range above: `(file kind, field, range)`, in the order of `docs/inputs.md`.
pub const TABLE: &[(&str, &str, Range)] = &[
    ("design", "layer[k].thickness_mm", LAYER_THICKNESS_MM),
    ("material", "density_kg_m3", DENSITY_KG_M3),
    ("material", "viscosity_pa_s", VISCOSITY_PA_S),
    ("material", "law.a_m_kpa", PLATEAU_KPA),
    ("material", "law.e_kpa", MODULUS_KPA),
    ("material", "law.m", PLATEAU_EXPONENT_M),
    ("material", "law.b_kpa", DENSIFICATION_KPA),
    ("material", "law.n", DENSIFICATION_EXPONENT_N),
    ("material", "law.strain[k]", TABLE_STRAIN),
    ("material", "law.stress_kpa[k]", TABLE_STRESS_KPA),
    ("occupant", "seated_mass_kg", SEATED_MASS_KG),
    ("occupant", "strip_fraction", STRIP_FRACTION),
    ("occupant", "mass_ratio", MASS_RATIO),
    ("occupant", "upper_body_fn_hz", UPPER_BODY_FN_HZ),
    ("occupant", "upper_body_zeta", UPPER_BODY_ZETA),
    ("occupant", "column_pitch_mm", COLUMN_PITCH_MM),
    ("occupant", "column_depth_mm", COLUMN_DEPTH_MM),
    ("occupant", "tissue_exponent_r", TISSUE_EXPONENT_R),
    (
        "occupant",
        "tissue_damping_ns_per_m",
        TISSUE_DAMPING_NS_PER_M,
    ),
    ("occupant", "thickness_mm[k]", TISSUE_THICKNESS_MM),
    ("occupant", "clearance_mm[k]", CLEARANCE_MM),
    ("occupant", "f0_n[k]", TISSUE_F0_N),
    ("surface", "grid.lateral_pitch_mm", CELL_PITCH_MM),
    ("surface", "grid.fore_aft_pitch_mm", CELL_PITCH_MM),
    ("surface", "grid.width_mm", SEAT_SIZE_MM),
    ("surface", "grid.depth_mm", SEAT_SIZE_MM),
    ("surface", "tuberosity_from_back_mm", SEAT_SIZE_MM),
    ("surface", "thigh_from_mm", SEAT_SIZE_MM),
    ("surface", "half_breadth_mm", SEAT_SIZE_MM),
    ("surface", "length_mm", SEAT_SIZE_MM),
    ("surface", "thigh.axis_mm", SEAT_SIZE_MM),
    ("surface", "load_fraction", LOAD_FRACTION),
    ("surface", "buttock_radius_mm", SHAPE_RADIUS_MM),
    ("surface", "thigh.half_width_mm", SHAPE_RADIUS_MM),
    ("surface", "thickness_mm (per cell)", TISSUE_THICKNESS_MM),
    ("surface", "thigh.thickness_mm", TISSUE_THICKNESS_MM),
    ("surface", "clearance_mm (per cell)", CLEARANCE_MM),
    ("surface", "thigh.clearance_mm", CLEARANCE_MM),
    ("surface", "thigh.rise_mm", CLEARANCE_MM),
    ("surface", "f0_kpa (per cell)", TISSUE_F0_KPA),
    ("surface", "thigh.f0_kpa", TISSUE_F0_KPA),
    (
        "surface",
        "tissue_damping_kpa_s_per_m",
        TISSUE_DAMPING_KPA_S_PER_M,
    ),
    (
        "apparent-mass parameters",
        "m1_kg, m2_kg, m3_kg",
        BODY_MASS_KG,
    ),
    (
        "apparent-mass parameters",
        "kb_n_per_m, kf_n_per_m",
        BODY_STIFFNESS_N_PER_M,
    ),
    (
        "apparent-mass parameters",
        "cb_ns_per_m, cf_ns_per_m",
        BODY_DAMPING_NS_PER_M,
    ),
    (
        "measured apparent mass",
        "frequency_hz",
        MEASURED_FREQUENCY_HZ,
    ),
    ("measured apparent mass", "modulus_kg", MEASURED_MODULUS_KG),
    ("measured apparent mass", "phase_deg", MEASURED_PHASE_DEG),
    ("transmissibility", "coherence", COHERENCE),
    ("PSD", "f_hz", PSD_FREQUENCY_HZ),
    ("PSD", "psd_m2s4_per_hz", PSD_M2S4_PER_HZ),
    (
        "recording",
        "ROW_SPACING, COL_SPACING, *_spacing_mm",
        SENSEL_SPACING_MM,
    ),
    (
        "recording",
        "sensel pressure (in kPa)",
        RECORDED_PRESSURE_KPA,
    ),
    (
        "recording",
        "SECONDS_PER_FRAME, seconds_per_frame",
        SECONDS_PER_FRAME,
    ),
    ("time history", "t_s", RECORD_TIME_S),
    ("time history", "sample interval", RECORD_INTERVAL_S),
    ("time history", "accel_ms2", RECORD_ACCEL_MS2),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// `docs/inputs.md` gives every range of [`TABLE`] in a row naming its field.
    #[test]
    fn docs_table_matches_the_code() {
        let doc = include_str!("../../docs/inputs.md");
        for (kind, field, r) in TABLE {
            let want = r.describe();
            let row = doc.lines().find(|l| {
                l.starts_with('|') && l.contains(&format!("`{field}`")) && l.contains(&want)
            });
            assert!(
                row.is_some(),
                "docs/inputs.md has no row for {kind} field `{field}` with range `{want}`"
            );
        }
    }
}
