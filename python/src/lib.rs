//! The `cushion` Python package's native module (`cushion._cushion`): the
//! library's designs, materials, occupants, the contact simulation, the
//! design search, the whole-seat pressure maps and the comfort measures,
//! with numpy arrays in and out and the library's errors as the Python
//! exceptions of `cushion._errors` (docs/python.md).
//!
//! Everything here calls the library's public API; the numbers come from
//! the same functions as the `cushion` command line's, so they are the same
//! bit for bit. Long computations (a batch of simulations, a search) run
//! with the interpreter's lock released.

#![warn(missing_docs)]

mod errors;
mod search;
mod simulate;

use cushion::cushion::Design as StripDesign;
use cushion::io::{
    defaults, design_file, material_file, occupant_file, population_file, surface_file,
};
use cushion::materials::{Material as LibMaterial, MaterialLibrary};
use cushion::occupant::Occupant as LibOccupant;
use cushion::population::{scale_occupant, Anthropometry};
use cushion::surface::SurfaceDesign;
use errors::{comfort_error, input_error};
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArrayLike1};
use pyo3::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// A cushion design: a strip design of 13 columns (docs/model.md §2.2) or a
/// surface design on a grid of cells (docs/surface.md).
#[derive(Clone)]
pub(crate) enum DesignKind {
    /// A strip design.
    Strip(StripDesign),
    /// A whole-seat surface design.
    Surface(SurfaceDesign),
}

/// A cushion design (Python `cushion.Design`).
#[pyclass(frozen, module = "cushion", name = "Design")]
#[derive(Clone)]
pub struct Design {
    pub(crate) kind: DesignKind,
}

impl Design {
    /// The design's name.
    fn name_str(&self) -> &str {
        match &self.kind {
            DesignKind::Strip(d) => &d.name,
            DesignKind::Surface(d) => &d.design.name,
        }
    }
}

#[pymethods]
impl Design {
    /// The reference design `name` (`stiff`, `shaped-3mat`, …, or a
    /// reference surface design such as `surface-shaped-3mat`).
    #[new]
    fn new(py: Python<'_>, name: &str) -> PyResult<Design> {
        reference_by_name(name).ok_or_else(|| {
            input_error(
                py,
                &cushion::io::InputError::Parse {
                    file: name.to_string(),
                    reason: format!(
                        "not a reference design name ({}); load a design file with cushion.load_design",
                        all_reference_names().join(", ")
                    ),
                },
            )
        })
    }

    /// A design from the text of a design file (TOML); `materials` checks
    /// its material names (default: the embedded library).
    #[staticmethod]
    #[pyo3(signature = (text, materials = None, name = "<text>"))]
    fn from_toml(
        py: Python<'_>,
        text: &str,
        materials: Option<&Bound<'_, PyAny>>,
        name: &str,
    ) -> PyResult<Design> {
        let lib = library_arg(py, materials)?;
        let kind = if surface_file::is_surface_file(text) {
            DesignKind::Surface(
                surface_file::parse_surface_design(
                    text,
                    name,
                    None,
                    &defaults::reference_design,
                    Some(&lib),
                )
                .map_err(|e| input_error(py, &e))?,
            )
        } else {
            DesignKind::Strip(
                design_file::parse_design(text, name, Some(&lib))
                    .map_err(|e| input_error(py, &e))?,
            )
        };
        Ok(Design { kind })
    }

    /// The design's name.
    #[getter]
    fn name(&self) -> String {
        self.name_str().to_string()
    }

    /// The design's description.
    #[getter]
    fn description(&self) -> String {
        match &self.kind {
            DesignKind::Strip(d) => d.description.clone(),
            DesignKind::Surface(d) => d.design.description.clone(),
        }
    }

    /// `"strip"` or `"surface"`.
    #[getter]
    fn kind(&self) -> &'static str {
        match &self.kind {
            DesignKind::Strip(_) => "strip",
            DesignKind::Surface(_) => "surface",
        }
    }

    /// The design file text (TOML) of a strip design.
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        match &self.kind {
            DesignKind::Strip(d) => Ok(design_file::design_to_toml(d)),
            DesignKind::Surface(d) => Err(errors::raise(
                py,
                "InputError",
                &format!(
                    "design '{}': a surface design is written as its file; to_toml writes strip designs",
                    d.design.name
                ),
            )),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "cushion.Design('{}', kind='{}')",
            self.name_str(),
            self.kind()
        )
    }
}

/// A foam material of the library (Python `cushion.Material`).
#[pyclass(frozen, module = "cushion", name = "Material")]
#[derive(Clone)]
pub struct Material {
    inner: LibMaterial,
}

#[pymethods]
impl Material {
    /// The material's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }
    /// The material's description.
    #[getter]
    fn description(&self) -> String {
        self.inner.description.clone()
    }
    /// Density \[kg/m³\].
    #[getter]
    fn density_kg_m3(&self) -> f64 {
        self.inner.density_kg_m3
    }
    /// Viscosity of the Voigt column \[Pa s\].
    #[getter]
    fn viscosity_pa_s(&self) -> f64 {
        self.inner.viscosity_pa_s
    }
    /// The compressive stress \[Pa\] at each strain of `strain` (compression
    /// positive, 0 ≤ ε < 1), as a float64 array of the same length.
    fn stress<'py>(
        &self,
        py: Python<'py>,
        strain: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let e = strain.as_slice()?;
        if let Some(k) = e
            .iter()
            .position(|v| !(v.is_finite() && (0.0..1.0).contains(v)))
        {
            return Err(errors::raise(
                py,
                "InputError",
                &format!(
                    "material '{}': strain[{k}] = {}: a strain must lie in 0 ≤ ε < 1",
                    self.inner.name, e[k]
                ),
            ));
        }
        let out: Vec<f64> = e.iter().map(|&x| self.inner.law.stress(x)).collect();
        Ok(out.into_pyarray(py))
    }
    fn __repr__(&self) -> String {
        format!("cushion.Material('{}')", self.inner.name)
    }
}

/// A material library (Python `cushion.Library`).
#[pyclass(frozen, module = "cushion", name = "Library")]
#[derive(Clone)]
pub struct Library {
    pub(crate) inner: Arc<MaterialLibrary>,
    /// The folder or file it was read from (None: the embedded library).
    pub(crate) path: Option<PathBuf>,
}

#[pymethods]
impl Library {
    /// The material names, sorted.
    fn names(&self) -> Vec<String> {
        self.inner.names()
    }
    /// The folder or file the library was read from (None: embedded).
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }
    fn __len__(&self) -> usize {
        self.inner.len()
    }
    fn __contains__(&self, name: &str) -> bool {
        self.inner.get(name).is_some()
    }
    fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<Material> {
        match self.inner.get(name) {
            Some(m) => Ok(Material { inner: m.clone() }),
            None => Err(PyErr::from_value(
                py.get_type::<pyo3::exceptions::PyKeyError>()
                    .call1((format!(
                        "no material '{name}' in the library (it has: {})",
                        self.inner.names().join(", ")
                    ),))?,
            )),
        }
    }
    fn __repr__(&self) -> String {
        format!("cushion.Library({} materials)", self.inner.len())
    }
}

/// An occupant of the strip model (Python `cushion.Occupant`).
#[pyclass(frozen, module = "cushion", name = "Occupant")]
#[derive(Clone)]
pub struct Occupant {
    pub(crate) inner: LibOccupant,
    /// Whether it is the embedded reference, unscaled (surface designs
    /// then sit on the reference body shape).
    pub(crate) reference: bool,
}

#[pymethods]
impl Occupant {
    /// The occupant's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }
    /// Seated mass `m_s` \[kg\].
    #[getter]
    fn seated_mass_kg(&self) -> f64 {
        self.inner.seated_mass_kg
    }
    /// Number of tissue columns.
    #[getter]
    fn n_columns(&self) -> usize {
        self.inner.columns.len()
    }
    /// Lateral centre of each tissue column from the centre line \[mm\].
    fn column_centres_mm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = (0..self.inner.columns.len())
            .map(|i| self.inner.column_centre_m(i) * 1e3)
            .collect();
        v.into_pyarray(py)
    }
    fn __repr__(&self) -> String {
        format!(
            "cushion.Occupant('{}', seated_mass_kg={})",
            self.inner.name, self.inner.seated_mass_kg
        )
    }
}

/// The library of a `materials=` argument: a `Library`, a path (folder of
/// material files or one catalogue), or None (the embedded library).
pub(crate) fn library_arg(
    py: Python<'_>,
    v: Option<&Bound<'_, PyAny>>,
) -> PyResult<Arc<MaterialLibrary>> {
    Ok(library_with_path(py, v)?.0)
}

/// [`library_arg`] with the path the library came from.
pub(crate) fn library_with_path(
    py: Python<'_>,
    v: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Arc<MaterialLibrary>, Option<PathBuf>)> {
    match v {
        None => Ok((embedded_library(), None)),
        Some(o) if o.is_none() => Ok((embedded_library(), None)),
        Some(o) => {
            if let Ok(l) = o.cast::<Library>() {
                let l = l.get();
                return Ok((l.inner.clone(), l.path.clone()));
            }
            let p: PathBuf = o.extract()?;
            let lib = defaults::library_or_embedded(Some(&p)).map_err(|e| input_error(py, &e))?;
            Ok((Arc::new(lib), Some(p)))
        }
    }
}

/// The occupant of an `occupant=` argument: an `Occupant`, a path to an
/// occupant file, or None (the reference).
pub(crate) fn occupant_arg(py: Python<'_>, v: Option<&Bound<'_, PyAny>>) -> PyResult<Occupant> {
    match v {
        None => Ok(reference_occupant()),
        Some(o) if o.is_none() => Ok(reference_occupant()),
        Some(o) => {
            if let Ok(occ) = o.cast::<Occupant>() {
                return Ok(occ.get().clone());
            }
            let p: PathBuf = o.extract()?;
            load_occupant_file(py, &p)
        }
    }
}

/// The embedded material library, parsed once.
pub(crate) fn embedded_library() -> Arc<MaterialLibrary> {
    static LIB: OnceLock<Arc<MaterialLibrary>> = OnceLock::new();
    LIB.get_or_init(|| Arc::new(defaults::embedded_library()))
        .clone()
}

/// The reference occupant, parsed once.
fn reference_occupant() -> Occupant {
    static OCC: OnceLock<cushion::occupant::Occupant> = OnceLock::new();
    Occupant {
        inner: OCC.get_or_init(defaults::reference_occupant).clone(),
        reference: true,
    }
}

fn load_occupant_file(py: Python<'_>, p: &Path) -> PyResult<Occupant> {
    Ok(Occupant {
        inner: occupant_file::load_occupant(p).map_err(|e| input_error(py, &e))?,
        reference: false,
    })
}

/// The design of a `design` argument: a `Design`, a reference design name,
/// or a path to a design file (checked against `lib`).
pub(crate) fn design_arg(
    py: Python<'_>,
    v: &Bound<'_, PyAny>,
    lib: &MaterialLibrary,
) -> PyResult<Design> {
    if let Ok(d) = v.cast::<Design>() {
        return Ok(d.get().clone());
    }
    let p: PathBuf = v.extract()?;
    if p.exists() {
        return load_design_path(py, &p, lib);
    }
    let name = p.display().to_string();
    if let Some(d) = reference_by_name(&name) {
        return Ok(d);
    }
    Err(input_error(
        py,
        &cushion::io::InputError::Parse {
            file: name,
            reason: format!(
                "no such design file, and not a reference design name ({})",
                all_reference_names().join(", ")
            ),
        },
    ))
}

/// The reference design (strip or surface) called `name`.
fn reference_by_name(name: &str) -> Option<Design> {
    if let Some(d) = defaults::reference_design(name) {
        return Some(Design {
            kind: DesignKind::Strip(d),
        });
    }
    defaults::reference_surface_design(name).map(|d| Design {
        kind: DesignKind::Surface(d),
    })
}

/// Every reference design name, strip then surface.
fn all_reference_names() -> Vec<&'static str> {
    let mut names = defaults::reference_design_names();
    names.extend(defaults::reference_surface_design_names());
    names
}

fn load_design_path(py: Python<'_>, p: &Path, lib: &MaterialLibrary) -> PyResult<Design> {
    let text = cushion::io::read_text(p).map_err(|e| input_error(py, &e))?;
    let kind = if surface_file::is_surface_file(&text) {
        DesignKind::Surface(
            surface_file::load_surface_design(p, &defaults::reference_design, lib)
                .map_err(|e| input_error(py, &e))?,
        )
    } else {
        DesignKind::Strip(design_file::load_design(p, lib).map_err(|e| input_error(py, &e))?)
    };
    Ok(Design { kind })
}

/// Loads the design file at `path` (a strip design, or a surface design
/// with a `[grid]` table); `materials` checks its material names.
#[pyfunction]
#[pyo3(signature = (path, materials = None))]
fn load_design(
    py: Python<'_>,
    path: PathBuf,
    materials: Option<&Bound<'_, PyAny>>,
) -> PyResult<Design> {
    let lib = library_arg(py, materials)?;
    load_design_path(py, &path, &lib)
}

/// The seven reference cushions of the paper, in the order of docs/model.md §2.2.
#[pyfunction]
fn reference_designs() -> Vec<Design> {
    defaults::reference_designs()
        .into_iter()
        .map(|d| Design {
            kind: DesignKind::Strip(d),
        })
        .collect()
}

/// Loads the material file at `path`.
#[pyfunction]
fn load_material(py: Python<'_>, path: PathBuf) -> PyResult<Material> {
    Ok(Material {
        inner: material_file::load_material(&path).map_err(|e| input_error(py, &e))?,
    })
}

/// The material library: the embedded one, or the one at `path` (a folder
/// of material files and catalogues, or one catalogue or material file).
#[pyfunction]
#[pyo3(signature = (path = None))]
fn library(py: Python<'_>, path: Option<PathBuf>) -> PyResult<Library> {
    let inner = match &path {
        None => embedded_library(),
        Some(p) => {
            Arc::new(defaults::library_or_embedded(Some(p)).map_err(|e| input_error(py, &e))?)
        }
    };
    Ok(Library { inner, path })
}

/// An occupant: the reference (no argument), the occupant file at `path`,
/// and/or scaled to a person's body mass \[kg\] and sitting hip breadth
/// \[mm\] (docs/occupants.md; a value not given is the reference person's).
#[pyfunction]
#[pyo3(signature = (path = None, *, body_mass_kg = None, hip_breadth_mm = None))]
fn occupant(
    py: Python<'_>,
    path: Option<PathBuf>,
    body_mass_kg: Option<f64>,
    hip_breadth_mm: Option<f64>,
) -> PyResult<Occupant> {
    let base = match &path {
        Some(p) => load_occupant_file(py, p)?,
        None => reference_occupant(),
    };
    if body_mass_kg.is_none() && hip_breadth_mm.is_none() {
        return Ok(base);
    }
    let r = Anthropometry::reference();
    let a = Anthropometry {
        body_mass_kg: body_mass_kg.unwrap_or(r.body_mass_kg),
        hip_breadth_mm: hip_breadth_mm.unwrap_or(r.hip_breadth_mm),
        sex: None,
        stature_mm: None,
        buttock_popliteal_length_mm: None,
    };
    // The ranges of a population file's members (docs/occupants.md).
    let file = "cushion.occupant()";
    let check = |field: &str, range: &cushion::io::range::Range, v: f64| {
        range.check(file, field, v).map_err(|e| input_error(py, &e))
    };
    check(
        "body_mass_kg",
        &population_file::BODY_MASS_KG,
        a.body_mass_kg,
    )?;
    check(
        "hip_breadth_mm",
        &population_file::HIP_BREADTH_MM,
        a.hip_breadth_mm,
    )?;
    Ok(Occupant {
        inner: scale_occupant(&base.inner, &a),
        reference: false,
    })
}

/// The complex ISO 2631-1 frequency weighting `name` (`Wk`, `Wd`, `Wc`) at
/// the frequencies `f` \[Hz\]: a complex128 array of `W(j 2π f)` [-]; its
/// absolute value is the weighting's magnitude.
#[pyfunction]
fn weighting<'py>(
    py: Python<'py>,
    name: &str,
    f: PyArrayLike1<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyArray1<num_complex::Complex64>>> {
    let w =
        cushion::comfort::weighting::Weighting::parse(name).map_err(|e| comfort_error(py, &e))?;
    let f = f.as_slice()?;
    if let Some(k) = f.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        return Err(errors::raise(
            py,
            "ComfortError",
            &format!("f[{k}] = {} Hz: a frequency must be finite and ≥ 0", f[k]),
        ));
    }
    let out: Vec<num_complex::Complex64> = f.iter().map(|&x| w.response(x)).collect();
    Ok(out.into_pyarray(py))
}

/// SEAT \[%\] of a seat-surface acceleration `seat` over the floor
/// acceleration `floor` \[m/s²\], both sampled every `dt` \[s\]:
/// `100 a_w,seat / a_w,floor` with the digital weighting `weighting`, over
/// the window after `settle` \[s\] (docs/comfort.md).
#[pyfunction]
#[pyo3(signature = (floor, seat, dt, weighting = "Wk", settle = 0.0))]
fn seat(
    py: Python<'_>,
    floor: PyArrayLike1<'_, f64, AllowTypeChange>,
    seat: PyArrayLike1<'_, f64, AllowTypeChange>,
    dt: f64,
    weighting: &str,
    settle: f64,
) -> PyResult<f64> {
    use cushion::comfort::measures::time_domain_measures;
    use cushion::comfort::spectra::TimeHistory;
    let w = cushion::comfort::weighting::Weighting::parse(weighting)
        .map_err(|e| comfort_error(py, &e))?;
    let input =
        TimeHistory::new(dt, floor.as_slice()?.to_vec()).map_err(|e| comfort_error(py, &e))?;
    let m = time_domain_measures(&input, seat.as_slice()?, w, settle)
        .map_err(|e| comfort_error(py, &e))?;
    Ok(m.seat_percent)
}

/// Vibration dose value `(∫ a_w⁴ dt)^¼` [m/s^1.75] of the acceleration
/// `signal` \[m/s²\] sampled every `dt` \[s\], weighted with the digital
/// `weighting` first (None: `signal` is already weighted).
#[pyfunction]
#[pyo3(signature = (signal, dt, weighting = Some("Wk")))]
fn vdv(
    py: Python<'_>,
    signal: PyArrayLike1<'_, f64, AllowTypeChange>,
    dt: f64,
    weighting: Option<&str>,
) -> PyResult<f64> {
    use cushion::comfort::weighting::{DigitalWeighting, Weighting};
    let x = signal.as_slice()?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(errors::raise(
            py,
            "ComfortError",
            &format!("sample interval {dt} s must be positive and finite"),
        ));
    }
    if let Some(k) = x.iter().position(|v| !v.is_finite()) {
        return Err(errors::raise(
            py,
            "ComfortError",
            &format!("sample {} is not finite", k + 1),
        ));
    }
    let aw = match weighting {
        None => x.to_vec(),
        Some(name) => {
            let w = Weighting::parse(name).map_err(|e| comfort_error(py, &e))?;
            DigitalWeighting::new(w, dt)
                .map_err(|e| comfort_error(py, &e))?
                .filter(x)
        }
    };
    Ok(cushion::comfort::measures::vdv_ms175(&aw, dt))
}

/// The names of the reference designs (strip, then surface).
#[pyfunction]
fn reference_design_names() -> Vec<&'static str> {
    all_reference_names()
}

/// The native module.
#[pymodule]
fn _cushion(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Design>()?;
    m.add_class::<Material>()?;
    m.add_class::<Library>()?;
    m.add_class::<Occupant>()?;
    m.add_function(wrap_pyfunction!(load_design, m)?)?;
    m.add_function(wrap_pyfunction!(reference_designs, m)?)?;
    m.add_function(wrap_pyfunction!(reference_design_names, m)?)?;
    m.add_function(wrap_pyfunction!(load_material, m)?)?;
    m.add_function(wrap_pyfunction!(library, m)?)?;
    m.add_function(wrap_pyfunction!(occupant, m)?)?;
    m.add_function(wrap_pyfunction!(weighting, m)?)?;
    m.add_function(wrap_pyfunction!(seat, m)?)?;
    m.add_function(wrap_pyfunction!(vdv, m)?)?;
    simulate::register(m)?;
    search::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
