//! `simulate`, `simulate_many` and `pressure_map`: a design solved on an
//! occupant with the library's contact model (the same calls as `cushion
//! simulate`), its results as numpy arrays, and the whole-seat pressure
//! maps of surface designs.

use crate::errors::{input_error, raise, Failure};
use crate::{design_arg, library_arg, occupant_arg, Design, DesignKind, Occupant};
use cushion::contact::linear::frequency_grid;
use cushion::contact::nonlinear::{nonlinear_sweep, HarmonicOptions, NonlinearSweep};
use cushion::contact::statics::{solve_static, DEFAULT_DENSIFICATION_STRAIN};
use cushion::contact::{ContactSystem, LinearModel, LinearSweep, StaticReport};
use cushion::io::{defaults, InputError};
use cushion::materials::MaterialLibrary;
use cushion::pressure::map::PressureMap as LibMap;
use cushion::report::contact_json::SimulationJson;
use cushion::report::pressure_map::{surface_json, SurfaceJson};
use cushion::surface::simulate::{run_surface, Band};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyList;
use rayon::prelude::*;

/// Most frequencies of a nonlinear sweep (each is a time integration): the
/// command line's limit.
const MAX_NONLINEAR_FREQUENCIES: usize = 2_000;
/// Largest seat acceleration amplitude of a nonlinear sweep \[m/s²\]: the
/// command line's limit.
const MAX_AMPLITUDE_MS2: f64 = 100.0;
/// Where the errors of a `simulate` argument say they come from.
const ARGS: &str = "cushion.simulate()";

/// What to compute, validated.
#[derive(Debug, Clone, Copy)]
struct Options {
    static_eq: bool,
    linear: bool,
    nonlinear: bool,
    f_min_hz: f64,
    f_max_hz: f64,
    f_step_hz: f64,
    amplitude_ms2: f64,
    densification_strain: f64,
}

fn value_error(field: &str, value: f64, reason: &str) -> InputError {
    InputError::Value {
        file: ARGS.into(),
        field: field.into(),
        value,
        reason: reason.into(),
        hint: String::new(),
    }
}

impl Options {
    #[allow(clippy::too_many_arguments)]
    fn new(
        static_eq: bool,
        linear: bool,
        nonlinear: bool,
        f: (f64, f64, f64),
        amplitude_ms2: f64,
        densification_strain: f64,
    ) -> Result<Options, InputError> {
        let n = cushion::io::range::grid_points(
            ARGS,
            ("f[0] (f_min)", "f[1] (f_max)", "f[2] (f_step)"),
            f.0,
            f.1,
            f.2,
        )?;
        if !(amplitude_ms2.is_finite() && amplitude_ms2 > 0.0 && amplitude_ms2 <= MAX_AMPLITUDE_MS2)
        {
            return Err(value_error(
                "amplitude_ms2",
                amplitude_ms2,
                &format!(
                    "must be positive, finite and at most {MAX_AMPLITUDE_MS2} m/s² (about 10 g)"
                ),
            ));
        }
        if !(densification_strain > 0.0 && densification_strain < 1.0) {
            return Err(value_error(
                "densification",
                densification_strain,
                "must lie strictly between 0 and 1",
            ));
        }
        if nonlinear && n > MAX_NONLINEAR_FREQUENCIES {
            return Err(value_error(
                "f[2] (f_step)",
                f.2,
                &format!(
                    "gives {n} frequencies, more than the {MAX_NONLINEAR_FREQUENCIES} a nonlinear sweep allows (each is a time integration); use a larger step"
                ),
            ));
        }
        Ok(Options {
            static_eq,
            linear,
            nonlinear,
            f_min_hz: f.0,
            f_max_hz: f.1,
            f_step_hz: f.2,
            amplitude_ms2,
            densification_strain,
        })
    }
}

/// One design's results, computed without the interpreter.
enum Outcome {
    Strip(Box<SimulationJson>),
    Surface(Box<SurfaceOutcome>),
}

struct SurfaceOutcome {
    json: SurfaceJson,
    map: LibMap,
    dynamic: Option<LibMap>,
}

/// Solves a strip design as `cushion simulate` does (static equilibrium,
/// then the sweeps asked for) and reports it as its `--json` does.
fn run_strip(
    occ: &cushion::occupant::Occupant,
    d: &cushion::cushion::Design,
    lib: &MaterialLibrary,
    o: &Options,
) -> Result<SimulationJson, Failure> {
    let ctx = |what: &str, e: &dyn std::fmt::Display| {
        Failure::Solver(format!("design '{}'{what}: {e}", d.name))
    };
    let sys = ContactSystem::new(occ, d, lib).map_err(|e| ctx("", &e))?;
    let st = solve_static(&sys).map_err(|e| ctx("", &e))?;
    let report = st.report(&sys, o.densification_strain);
    let linear = if o.linear {
        Some(
            LinearModel::new(&sys, &st)
                .sweep(o.f_min_hz, o.f_max_hz, o.f_step_hz)
                .map_err(|e| ctx(": linearised sweep", &e))?,
        )
    } else {
        None
    };
    let nonlinear = if o.nonlinear {
        let freqs = frequency_grid(o.f_min_hz, o.f_max_hz, o.f_step_hz);
        let opts = HarmonicOptions {
            amplitude_ms2: o.amplitude_ms2,
            ..HarmonicOptions::default()
        };
        Some(nonlinear_sweep(&sys, &st, &freqs, &opts).map_err(|e| ctx(": nonlinear sweep", &e))?)
    } else {
        None
    };
    let j = SimulationJson::of(
        &d.name,
        &sys,
        o.static_eq.then_some(&report),
        linear.as_ref(),
        nonlinear.as_ref(),
        None,
    );
    cushion::report::finite::check_finite(&j).map_err(|e| ctx("", &e))?;
    Ok(j)
}

/// Solves a surface design on the occupant's surface (the reference body
/// shape, or the shape over a strip occupant) as `cushion simulate` does.
fn run_surface_design(
    occ: &Occupant,
    d: &cushion::surface::SurfaceDesign,
    lib: &MaterialLibrary,
    o: &Options,
) -> Result<SurfaceOutcome, Failure> {
    let name = &d.design.name;
    if o.nonlinear {
        return Err(Failure::Input(value_error(
            "nonlinear",
            1.0,
            &format!("design '{name}': the nonlinear sweep of a surface design is not available from Python; `cushion simulate --nonlinear` runs it"),
        )));
    }
    let shape = if occ.reference {
        defaults::reference_surface_shape().0
    } else {
        defaults::surface_shape_over(&occ.inner).0
    };
    let surf = shape.on(d.grid).map_err(|e| {
        Failure::Solver(format!(
            "design '{name}': occupant surface '{}': {e}",
            shape.name
        ))
    })?;
    let band = o.linear.then_some(Band {
        f_min_hz: o.f_min_hz,
        f_max_hz: o.f_max_hz,
        f_step_hz: o.f_step_hz,
    });
    let run = run_surface(&surf, d, lib, o.densification_strain, band)
        .map_err(|e| Failure::Solver(format!("design '{name}': {e}")))?;
    let json = surface_json(&run);
    cushion::report::finite::check_finite(&json)
        .map_err(|e| Failure::Solver(format!("design '{name}': {e}")))?;
    Ok(SurfaceOutcome {
        json,
        map: run.map.clone(),
        dynamic: run.linear.as_ref().map(|l| l.dynamic_map.clone()),
    })
}

fn run_one(
    occ: &Occupant,
    d: &Design,
    lib: &MaterialLibrary,
    o: &Options,
) -> Result<Outcome, Failure> {
    match &d.kind {
        DesignKind::Strip(s) => Ok(Outcome::Strip(Box::new(run_strip(&occ.inner, s, lib, o)?))),
        DesignKind::Surface(s) => Ok(Outcome::Surface(Box::new(run_surface_design(
            occ, s, lib, o,
        )?))),
    }
}

fn to_py(py: Python<'_>, o: Outcome) -> PyResult<Py<PyAny>> {
    Ok(match o {
        Outcome::Strip(j) => Py::new(py, SimulationResult { json: *j })?.into_any(),
        Outcome::Surface(s) => Py::new(py, SurfaceResult { inner: *s })?.into_any(),
    })
}

/// A `Vec<Vec<f64>>` of equal rows as a 2-D float64 array (rows × columns).
fn array2<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let nc = rows.first().map_or(0, Vec::len);
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    flat.into_pyarray(py).reshape([rows.len(), nc])
}

fn array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A serialisable value as the Python object `json.loads` makes of its JSON.
fn to_python<T: serde::Serialize>(py: Python<'_>, v: &T) -> PyResult<Py<PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| {
        raise(
            py,
            "CushionError",
            &format!("cannot serialise a result: {e}"),
        )
    })?;
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

/// The static equilibrium of a strip design (docs/model.md §2.4).
#[pyclass(frozen, module = "cushion", name = "StaticResult")]
pub struct StaticResult {
    inner: StaticReport,
}

#[pymethods]
impl StaticResult {
    /// Pelvis sink `−x2` \[mm\].
    #[getter]
    fn sink_mm(&self) -> f64 {
        self.inner.sink_mm
    }
    /// Contact force per column \[N\], float64 array of shape (13,).
    #[getter]
    fn column_forces_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.column_forces_n)
    }
    /// Contact pressure `F_i/A` per column \[kPa\], shape (13,).
    #[getter]
    fn pressures_kpa<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.pressures_kpa)
    }
    /// Contact pressure per column \[mmHg\], shape (13,).
    #[getter]
    fn pressures_mmhg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.pressures_mmhg)
    }
    /// Tissue compression ratio `δ_T/T⁰` per column [-], shape (13,).
    #[getter]
    fn tissue_compression<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.tissue_compression)
    }
    /// Largest column force \[N\].
    #[getter]
    fn peak_n(&self) -> f64 {
        self.inner.peak_n
    }
    /// Peak-to-mean ratio of the column forces [-].
    #[getter]
    fn pmr(&self) -> f64 {
        self.inner.pmr
    }
    /// Coefficient of variation of the column forces [-].
    #[getter]
    fn cv(&self) -> f64 {
        self.inner.cv
    }
    /// Columns in contact.
    #[getter]
    fn contact_columns(&self) -> usize {
        self.inner.contact_columns
    }
    /// Largest strain of the top layer (None: no such layer).
    #[getter]
    fn max_strain_upper(&self) -> Option<f64> {
        self.inner.max_strain_upper
    }
    /// Largest strain of the bottom layer (None: a one-layer design).
    #[getter]
    fn max_strain_lower(&self) -> Option<f64> {
        self.inner.max_strain_lower
    }
    /// Sum of the column forces \[N\].
    #[getter]
    fn total_force_n(&self) -> f64 {
        self.inner.total_force_n
    }
    /// Weight carried \[N\].
    #[getter]
    fn weight_n(&self) -> f64 {
        self.inner.weight_n
    }
    /// The raised flags (`tissue_bottoming_out:column6`, …).
    #[getter]
    fn flags(&self) -> Vec<String> {
        self.inner.flags.labels()
    }
}

/// The linearised frequency response of a strip design (docs/model.md §2.4).
#[pyclass(frozen, module = "cushion", name = "LinearResult")]
pub struct LinearResult {
    inner: LinearSweep,
}

#[pymethods]
impl LinearResult {
    /// Frequencies \[Hz\], shape (nf,).
    #[getter]
    fn frequencies_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.frequencies_hz)
    }
    /// `|F̂_i(f)|` [N per m/s²], shape (nf, 13).
    #[getter]
    fn column_amplitude_n_per_ms2<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array2(py, &self.inner.column_amplitude_n_per_ms2)
    }
    /// Contact resonance \[Hz\] (None: the largest response is at a band edge).
    #[getter]
    fn resonance_hz(&self) -> Option<f64> {
        self.inner.resonance_hz
    }
    /// `"lower"` or `"upper"` when the largest response is at that band edge.
    #[getter]
    fn resonance_band_edge(&self) -> Option<&'static str> {
        self.inner.resonance_band_edge.map(edge)
    }
    /// Frequency of the largest response in the band \[Hz\].
    #[getter]
    fn peak_frequency_hz(&self) -> f64 {
        self.inner.peak_frequency_hz
    }
    /// Largest column amplitude in the band [N per m/s²].
    #[getter]
    fn peak_amplitude_n_per_ms2(&self) -> f64 {
        self.inner.peak_amplitude_n_per_ms2
    }
}

fn edge(e: cushion::contact::resonance::BandEdge) -> &'static str {
    match e {
        cushion::contact::resonance::BandEdge::Lower => "lower",
        cushion::contact::resonance::BandEdge::Upper => "upper",
    }
}

/// The nonlinear harmonic sweep of a strip design (docs/model.md §2.4).
#[pyclass(frozen, module = "cushion", name = "NonlinearResult")]
pub struct NonlinearResult {
    inner: NonlinearSweep,
}

#[pymethods]
impl NonlinearResult {
    /// Frequencies \[Hz\], shape (nf,).
    #[getter]
    fn frequencies_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.frequencies_hz)
    }
    /// Largest contact force over the steady period \[N\], shape (nf, 13).
    #[getter]
    fn column_max_n<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array2(py, &self.inner.column_max_n)
    }
    /// Smallest contact force over the steady period \[N\], shape (nf, 13).
    #[getter]
    fn column_min_n<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array2(py, &self.inner.column_min_n)
    }
    /// First-harmonic amplitude of the contact force \[N\], shape (nf, 13).
    #[getter]
    fn column_first_harmonic_n<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array2(py, &self.inner.column_first_harmonic_n)
    }
    /// Nonlinear resonance \[Hz\] (None: at a band edge).
    #[getter]
    fn resonance_hz(&self) -> Option<f64> {
        self.inner.resonance_hz
    }
    /// `"lower"` or `"upper"` when the largest response is at that band edge.
    #[getter]
    fn resonance_band_edge(&self) -> Option<&'static str> {
        self.inner.resonance_band_edge.map(edge)
    }
    /// Frequency of the largest first harmonic \[Hz\].
    #[getter]
    fn peak_frequency_hz(&self) -> f64 {
        self.inner.peak_frequency_hz
    }
    /// Largest first-harmonic column force \[N\].
    #[getter]
    fn peak_first_harmonic_n(&self) -> f64 {
        self.inner.peak_first_harmonic_n
    }
}

/// The results of a strip design: the sections of `cushion simulate --json`.
#[pyclass(frozen, module = "cushion", name = "SimulationResult")]
pub struct SimulationResult {
    json: SimulationJson,
}

#[pymethods]
impl SimulationResult {
    /// The design's name.
    #[getter]
    fn design(&self) -> String {
        self.json.design.clone()
    }
    /// `"strip"`.
    #[getter]
    fn kind(&self) -> &'static str {
        "strip"
    }
    /// The static equilibrium (None: `static=False`).
    #[getter]
    fn r#static(&self) -> Option<StaticResult> {
        self.json
            .static_
            .clone()
            .map(|inner| StaticResult { inner })
    }
    /// The interface-pressure measures of the static result as a dict
    /// (None: not run, or no column in contact).
    #[getter]
    fn interface_pressure(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.json
            .interface_pressure
            .as_ref()
            .map(|m| to_python(py, m))
            .transpose()
    }
    /// The linearised response (None: `linear=False`).
    #[getter]
    fn linear(&self) -> Option<LinearResult> {
        self.json.linear.clone().map(|inner| LinearResult { inner })
    }
    /// The nonlinear sweep (None: `nonlinear=False`).
    #[getter]
    fn nonlinear(&self) -> Option<NonlinearResult> {
        self.json
            .nonlinear
            .clone()
            .map(|inner| NonlinearResult { inner })
    }
    /// The report as the dict of `cushion simulate --json` (one design's object).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, &self.json)
    }
    fn __repr__(&self) -> String {
        format!("cushion.SimulationResult(design='{}')", self.json.design)
    }
}

/// The results of a surface design: the JSON of `cushion simulate` on a
/// surface design, and its pressure maps.
#[pyclass(frozen, module = "cushion", name = "SurfaceResult")]
pub struct SurfaceResult {
    inner: SurfaceOutcome,
}

#[pymethods]
impl SurfaceResult {
    /// The design's name.
    #[getter]
    fn design(&self) -> String {
        self.inner.json.design.clone()
    }
    /// `"surface"`.
    #[getter]
    fn kind(&self) -> &'static str {
        "surface"
    }
    /// Pelvis sink \[mm\].
    #[getter]
    fn sink_mm(&self) -> f64 {
        self.inner.json.sink_mm
    }
    /// Share of the load on the 48 mm band through the tuberosities [-].
    #[getter]
    fn strip_band_share(&self) -> f64 {
        self.inner.json.strip_band_share
    }
    /// Static contact force of each modelled cell \[N\], shape (n_cells,),
    /// in the order of `to_dict()["cells"]`.
    #[getter]
    fn cell_forces_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self.inner.json.cells.iter().map(|c| c.force_n).collect();
        v.into_pyarray(py)
    }
    /// The whole-seat map's measures as a dict (None: no cell reaches 5 mmHg).
    #[getter]
    fn measures(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.inner
            .json
            .pressure_map
            .as_ref()
            .map(|m| to_python(py, m))
            .transpose()
    }
    /// The report as the dict of `cushion simulate --json` on a surface design.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, &self.inner.json)
    }
    fn __repr__(&self) -> String {
        format!("cushion.SurfaceResult(design='{}')", self.inner.json.design)
    }
}

/// A whole-seat pressure map on its grid.
#[pyclass(frozen, module = "cushion", name = "PressureMap")]
pub struct PressureMap {
    map: LibMap,
    kind: &'static str,
}

#[pymethods]
impl PressureMap {
    /// `"static"` (kPa) or `"dynamic"` (kPa per m/s² at the seat resonance).
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind
    }
    /// Pressure per cell, float64 array of shape (rows, columns): row 0 at
    /// the back of the seat, column 0 at the right edge \[kPa; kPa per m/s²
    /// for a dynamic map\].
    #[getter]
    fn kpa<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let g = &self.map.grid;
        self.map
            .pressures_kpa
            .clone()
            .into_pyarray(py)
            .reshape([g.rows, g.columns])
    }
    /// The same map in mmHg (mmHg per m/s² for a dynamic map), shape (rows, columns).
    #[getter]
    fn mmhg<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let g = &self.map.grid;
        let v: Vec<f64> = (0..g.n_cells()).map(|k| self.map.mmhg(k)).collect();
        v.into_pyarray(py).reshape([g.rows, g.columns])
    }
    /// Lateral pitch of the cells \[mm\].
    #[getter]
    fn lateral_pitch_mm(&self) -> f64 {
        self.map.grid.lateral_pitch_m * 1e3
    }
    /// Fore-aft pitch of the cells \[mm\].
    #[getter]
    fn fore_aft_pitch_mm(&self) -> f64 {
        self.map.grid.fore_aft_pitch_m * 1e3
    }
    /// `(rows, columns)`.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.map.grid.rows, self.map.grid.columns)
    }
    /// Lateral centre of each column from the centre line \[mm\] (negative:
    /// right), shape (columns,).
    #[getter]
    fn lateral_centres_mm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let g = &self.map.grid;
        let v: Vec<f64> = (0..g.columns)
            .map(|c| g.lateral_centre_m(c) * 1e3)
            .collect();
        v.into_pyarray(py)
    }
    /// Fore-aft centre of each row from the back of the seat \[mm\], shape (rows,).
    #[getter]
    fn fore_aft_centres_mm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let g = &self.map.grid;
        let v: Vec<f64> = (0..g.rows).map(|r| g.fore_aft_centre_m(r) * 1e3).collect();
        v.into_pyarray(py)
    }
    fn __repr__(&self) -> String {
        let g = &self.map.grid;
        format!(
            "cushion.PressureMap(kind='{}', rows={}, columns={}, pitch={} × {} mm)",
            self.kind,
            g.rows,
            g.columns,
            g.lateral_pitch_m * 1e3,
            g.fore_aft_pitch_m * 1e3
        )
    }
}

/// The pressure map of a simulated surface design: `"static"` or
/// `"dynamic"` (the latter needs `linear=True`); or of a pressure-mat
/// recording given by its path, read with the defaults of
/// [`read_recording`].
#[pyfunction]
#[pyo3(signature = (result, kind = "static"))]
fn pressure_map(py: Python<'_>, result: &Bound<'_, PyAny>, kind: &str) -> PyResult<PressureMap> {
    if let Ok(s) = result.cast::<SurfaceResult>() {
        let s = s.get();
        return match kind {
            "static" => Ok(PressureMap {
                map: s.inner.map.clone(),
                kind: "static",
            }),
            "dynamic" => match &s.inner.dynamic {
                Some(m) => Ok(PressureMap {
                    map: m.clone(),
                    kind: "dynamic",
                }),
                None => Err(raise(
                    py,
                    "InputError",
                    &format!(
                        "design '{}': the dynamic map needs the linearised response: simulate with linear=True",
                        s.inner.json.design
                    ),
                )),
            },
            other => Err(raise(
                py,
                "InputError",
                &format!("kind '{other}': a pressure map is 'static' or 'dynamic'"),
            )),
        };
    }
    if let Ok(s) = result.cast::<SimulationResult>() {
        return Err(raise(
            py,
            "InputError",
            &format!(
                "design '{}' is a strip design (13 columns, no grid): simulate a surface design (cushion.Design('surface-shaped-3mat'), docs/surface.md) for a pressure map",
                s.get().json.design
            ),
        ));
    }
    if let Ok(path) = result.extract::<std::path::PathBuf>() {
        if kind != "static" {
            return Err(raise(
                py,
                "InputError",
                &format!("kind '{kind}': a recording's map is the recorded one (kind 'static'); read it with cushion.read_recording for its options"),
            ));
        }
        return read_recording(
            py, path, None, None, None, None, None, "bottom", "right", None, None,
        );
    }
    Err(raise(
        py,
        "InputError",
        "pressure_map takes a SurfaceResult of cushion.simulate or the path of a pressure-mat recording",
    ))
}

/// The map of a pressure-mat recording (docs/pressure-mat.md): a Tekscan
/// ASCII export, or a CSV grid whose sensel spacing \[mm\] and unit
/// (`mmHg`, `kPa`, `psi`, `N/cm^2`) come from the arguments or its sidecar
/// `RECORDING.toml`; turned to the seat by the printed edges at the front
/// and at the occupant's left; the mean over every frame, the frame
/// numbered `frame`, or the mean over the `last_seconds` of the recording.
/// The same reading and map as `cushion pressure-map`.
#[pyfunction]
#[pyo3(signature = (path, *, spacing_mm = None, row_spacing_mm = None, column_spacing_mm = None, unit = None, seconds_per_frame = None, front_edge = "bottom", left_edge = "right", frame = None, last_seconds = None))]
#[allow(clippy::too_many_arguments)]
fn read_recording(
    py: Python<'_>,
    path: std::path::PathBuf,
    spacing_mm: Option<f64>,
    row_spacing_mm: Option<f64>,
    column_spacing_mm: Option<f64>,
    unit: Option<&str>,
    seconds_per_frame: Option<f64>,
    front_edge: &str,
    left_edge: &str,
    frame: Option<i64>,
    last_seconds: Option<f64>,
) -> PyResult<PressureMap> {
    use cushion::io::recording::{grid_csv::grid_meta, load_recording};
    use cushion::pressure::recording::{Edge, FrameChoice, Orientation};
    let bad = |m: String| raise(py, "InputError", &m);
    let edge = |what: &str, v: &str| -> PyResult<Edge> {
        v.parse::<Edge>().map_err(|e| bad(format!("{what}: {e}")))
    };
    let orientation = Orientation {
        front: edge("front_edge", front_edge)?,
        occupant_left: edge("left_edge", left_edge)?,
    };
    let given = spacing_mm.is_some() || row_spacing_mm.is_some() || column_spacing_mm.is_some();
    let meta = match (unit, given) {
        (Some(u), _) => Some(
            grid_meta(
                "arguments",
                spacing_mm.or(row_spacing_mm),
                spacing_mm.or(column_spacing_mm),
                u,
                seconds_per_frame,
            )
            .map_err(|e| input_error(py, &e))?,
        ),
        (None, true) => return Err(bad(
            "spacing_mm without unit: give the unit of the values too (mmHg, kPa, psi or N/cm^2)"
                .into(),
        )),
        (None, false) => None,
    };
    let choice = match (frame, last_seconds) {
        (Some(_), Some(_)) => return Err(bad("frame and last_seconds: give one of them".into())),
        (Some(n), None) => FrameChoice::Number(n),
        (None, Some(s)) => FrameChoice::LastSeconds(
            cushion::io::limits::SECONDS_PER_FRAME
                .check("arguments", "last_seconds", s)
                .map_err(|e| input_error(py, &e))?,
        ),
        (None, None) => FrameChoice::All,
    };
    let read = load_recording(&path, meta.as_ref()).map_err(|e| input_error(py, &e))?;
    let rec = read.recording;
    let idx = rec
        .frames_of(choice)
        .map_err(|e| bad(format!("{}: {e}", rec.name)))?;
    let map = rec
        .map(&rec.mean_of(&idx), orientation)
        .map_err(|e| bad(format!("{}: {e}", rec.name)))?;
    Ok(PressureMap {
        map,
        kind: "recorded",
    })
}

/// Simulates `design` (a `Design`, a reference design name or a design
/// file) on `occupant` (default: the reference).
#[pyfunction]
#[pyo3(signature = (design, occupant = None, r#static = true, linear = false, nonlinear = false, f = (0.25, 20.0, 0.25), *, materials = None, amplitude_ms2 = 1.0, densification = DEFAULT_DENSIFICATION_STRAIN))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    design: &Bound<'_, PyAny>,
    occupant: Option<&Bound<'_, PyAny>>,
    r#static: bool,
    linear: bool,
    nonlinear: bool,
    f: (f64, f64, f64),
    materials: Option<&Bound<'_, PyAny>>,
    amplitude_ms2: f64,
    densification: f64,
) -> PyResult<Py<PyAny>> {
    let o = Options::new(r#static, linear, nonlinear, f, amplitude_ms2, densification)
        .map_err(|e| input_error(py, &e))?;
    let lib = library_arg(py, materials)?;
    let occ = occupant_arg(py, occupant)?;
    let d = design_arg(py, design, &lib)?;
    let out = if o.nonlinear {
        // A nonlinear sweep takes seconds: other threads run meanwhile.
        py.detach(|| run_one(&occ, &d, &lib, &o))
    } else {
        run_one(&occ, &d, &lib, &o)
    };
    to_py(py, out.map_err(|e| e.into_py(py))?)
}

/// Simulates every design of `designs` as `simulate` does, in parallel on
/// `threads` threads (default: all cores) with the interpreter's lock
/// released; returns the results in the order of `designs`.
#[pyfunction]
#[pyo3(signature = (designs, occupant = None, r#static = true, linear = false, nonlinear = false, f = (0.25, 20.0, 0.25), *, materials = None, amplitude_ms2 = 1.0, densification = DEFAULT_DENSIFICATION_STRAIN, threads = None))]
#[allow(clippy::too_many_arguments)]
fn simulate_many<'py>(
    py: Python<'py>,
    designs: &Bound<'py, PyAny>,
    occupant: Option<&Bound<'py, PyAny>>,
    r#static: bool,
    linear: bool,
    nonlinear: bool,
    f: (f64, f64, f64),
    materials: Option<&Bound<'py, PyAny>>,
    amplitude_ms2: f64,
    densification: f64,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyList>> {
    let o = Options::new(r#static, linear, nonlinear, f, amplitude_ms2, densification)
        .map_err(|e| input_error(py, &e))?;
    let lib = library_arg(py, materials)?;
    let occ = occupant_arg(py, occupant)?;
    let ds: Vec<Design> = designs
        .try_iter()?
        .map(|d| design_arg(py, &d?, &lib))
        .collect::<PyResult<_>>()?;
    if threads == Some(0) {
        return Err(input_error(
            py,
            &value_error("threads", 0.0, "must be at least 1"),
        ));
    }
    let outs: Result<Vec<Outcome>, Failure> = py.detach(|| {
        let work = || ds.par_iter().map(|d| run_one(&occ, d, &lib, &o)).collect();
        match threads {
            None => work(),
            Some(t) => match rayon::ThreadPoolBuilder::new().num_threads(t).build() {
                Ok(pool) => pool.install(work),
                Err(e) => Err(Failure::Solver(format!("cannot start {t} threads: {e}"))),
            },
        }
    });
    let outs = outs.map_err(|e| e.into_py(py))?;
    let items: Vec<Py<PyAny>> = outs
        .into_iter()
        .map(|o| to_py(py, o))
        .collect::<PyResult<_>>()?;
    PyList::new(py, items)
}

/// The time \[s\] of `number` runs of the Rust call that `simulate(design,
/// linear=linear)` wraps (the reference occupant, the embedded library),
/// without the Python side: the baseline of python/bench/bench_simulate.py,
/// measured in the same process as the Python calls it is compared with.
#[pyfunction]
#[pyo3(signature = (design, linear, number))]
fn _time_rust_simulate(
    py: Python<'_>,
    design: &Bound<'_, PyAny>,
    linear: bool,
    number: usize,
) -> PyResult<f64> {
    let o = Options::new(
        true,
        linear,
        false,
        (0.25, 20.0, 0.25),
        1.0,
        DEFAULT_DENSIFICATION_STRAIN,
    )
    .map_err(|e| input_error(py, &e))?;
    let lib = library_arg(py, None)?;
    let occ = occupant_arg(py, None)?;
    let d = design_arg(py, design, &lib)?;
    let t0 = std::time::Instant::now();
    for _ in 0..number {
        std::hint::black_box(
            run_one(&occ, std::hint::black_box(&d), &lib, &o).map_err(|e| e.into_py(py))?,
        );
    }
    Ok(t0.elapsed().as_secs_f64())
}

/// Registers the functions and classes of this file.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<StaticResult>()?;
    m.add_class::<LinearResult>()?;
    m.add_class::<NonlinearResult>()?;
    m.add_class::<SimulationResult>()?;
    m.add_class::<SurfaceResult>()?;
    m.add_class::<PressureMap>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(pressure_map, m)?)?;
    m.add_function(wrap_pyfunction!(read_recording, m)?)?;
    m.add_function(wrap_pyfunction!(_time_rust_simulate, m)?)?;
    Ok(())
}
