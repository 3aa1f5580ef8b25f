//! The ring design problem as an [`Nlp`]: typed base requests (one per operating
//! point, with weights), the design set on them with [`DesignInput::set`], the
//! summaries read with [`SummaryOut::get`], every point through
//! [`RingProblem::evaluate_point`] and its cache.
//!
//! Every design solved is noted in the problem's [`Solved`] ledger (its point,
//! whether it failed), which the run's checkpoints carry: the result's
//! `evaluations` and `failed_evaluations` are the whole run's, resumed or not.
//! A failed evaluation (refused by the core, not valid, a figure null or not
//! finite) is never a value: the optimisers reject or penalise it.
//!
//! The variables' bounds are checked where the request enters ([`build`]):
//! each bound is a design the core must accept (its ranges, `request::range`,
//! read by the core's own check), or the request is refused naming
//! `variables.<field>.min` or `.max`.

use super::request::{bad, Constraint, OptimisationRequest};
use super::result::DesignResult;
use crate::checkpoint::{Ledger, Record};
use crate::nlp::{Nlp, Values};
use ringpack::report::{DiagnosticsOut, SummaryField, SummaryOut};
use ringpack::request::{resolve_deferred, DesignField, DesignInput, EvalRequest, InputError};
use ringpack::request::{OperatingInput, ResolvedDesign};
use std::collections::{BTreeMap, HashMap};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// Clearance kept between the cold end gap and its thermal closure [mm].
pub const BUTTING_MARGIN_MM: f64 = 0.01;

/// The cold end gap [mm] of the ring the thermal closure is measured on: wide
/// enough that no ring butts (the closure does not depend on the gap).
const WIDE_END_GAP_MM: f64 = 5.0;

/// Default bounds from practice of each design field (issue 5): axial height
/// 0.7-2.0 mm, tension 4-25 N, cold end gap 0.15-0.6 mm, barrel offset within
/// +-40 % of the face of axial height `axial_height_mm`, crown height 2-20 um;
/// (issue 16) second ring tension 4-25 N and running gap 0.2-1.0 mm, oil ring
/// tension 10-60 N and running gap 0.2-1.2 mm (passenger-car rings of 75-100
/// mm bores).
pub fn default_bounds(field: DesignField, axial_height_mm: f64) -> (f64, f64) {
    match field {
        DesignField::AxialHeightMm => (0.7, 2.0),
        DesignField::TensionN => (4.0, 25.0),
        DesignField::EndGapMm => (0.15, 0.6),
        DesignField::CrownHeightUm => (2.0, 20.0),
        DesignField::BarrelOffsetUm => {
            let half = 0.4 * axial_height_mm * 1e3 / 2.0;
            (-half, half)
        }
        DesignField::SecondRingTensionN => (4.0, 25.0),
        DesignField::SecondRingHotGapMm => (0.2, 1.0),
        DesignField::OilRingTensionN => (10.0, 60.0),
        DesignField::OilRingHotGapMm => (0.2, 1.2),
    }
}

/// Why a design could not be evaluated: a failed evaluation, never a value.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The run was cancelled: every evaluation asked for after it fails.
    Cancelled,
    /// The core refused the request at this design.
    Input(InputError),
    /// The evaluation ran but its diagnostics are not `valid` (an artefact of
    /// the solve, not a value).
    NotValid {
        /// Steps that did not converge.
        failed_steps: usize,
        /// Steps whose friction aids the motion.
        friction_aiding_steps: usize,
        /// The cycles of the orbit (0: not periodic).
        orbit_cycles: usize,
    },
    /// A figure the objective or a constraint names is not computed here, or
    /// is not finite.
    Missing(SummaryField),
}

impl Failure {
    fn not_valid(d: &DiagnosticsOut) -> Self {
        Failure::NotValid {
            failed_steps: d.failed_steps,
            friction_aiding_steps: d.friction_aiding_steps,
            orbit_cycles: d.orbit_cycles,
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Cancelled => f.write_str("the optimisation was cancelled"),
            Failure::Input(e) => f.write_str(&e.message),
            Failure::NotValid {
                failed_steps,
                friction_aiding_steps,
                orbit_cycles,
            } => write!(
                f,
                "the evaluation at this design is not valid: {failed_steps} failed steps, \
                 {friction_aiding_steps} steps whose friction aids the motion, orbit of \
                 {orbit_cycles} cycles (0: not periodic)"
            ),
            Failure::Missing(field) => {
                write!(f, "{field} is null or not finite at this design")
            }
        }
    }
}

impl std::error::Error for Failure {}

/// The summaries of one design at every operating point, or why it failed.
type Evaluated = Result<Vec<SummaryOut>, Failure>;

/// The figure `field` of a summary, or the failure where it is null or not
/// finite.
fn figure(s: &SummaryOut, field: SummaryField) -> Result<f64, Failure> {
    s.get(field)
        .filter(|v| v.is_finite())
        .ok_or(Failure::Missing(field))
}

/// Every design solved in a run: its point (the coordinates' bits) and whether
/// its evaluation failed. A [`Ledger`]: the run's checkpoints carry it, so that
/// the counts of a resumed run are the whole run's (a design solved before the
/// checkpoint and solved again after the resume, its cache lost, is one).
#[derive(Debug, Default)]
pub struct Solved(Mutex<BTreeMap<Vec<u64>, bool>>);

impl Solved {
    fn note(&self, key: Vec<u64>, failed: bool) {
        self.0.lock().expect("solved").insert(key, failed);
    }

    /// Designs solved.
    pub fn count(&self) -> usize {
        self.0.lock().expect("solved").len()
    }

    /// Designs whose evaluation failed.
    pub fn failed(&self) -> usize {
        self.0
            .lock()
            .expect("solved")
            .values()
            .filter(|f| **f)
            .count()
    }
}

impl Ledger for Solved {
    fn record(&self) -> Record {
        let points = self.0.lock().expect("solved");
        Record {
            points: points.iter().map(|(k, f)| (k.clone(), *f)).collect(),
        }
    }

    fn restore(&self, record: Record) {
        let mut points = self.0.lock().expect("solved");
        points.extend(record.points);
    }
}

/// An upper bound on the weighted mean of a second objective (the front's
/// sweep): (mean - level) / scale <= 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Epsilon {
    pub field: SummaryField,
    pub level: f64,
    pub scale: f64,
}

/// A design variable: its field and bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Variable {
    field: DesignField,
    lower: f64,
    upper: f64,
}

impl Variable {
    /// The value at the scaled coordinate u (0 at the lower bound, 1 at the upper).
    fn value(&self, u: f64) -> f64 {
        self.lower + u * (self.upper - self.lower)
    }
}

/// The design problem, ready for an optimiser.
pub struct RingProblem {
    /// Evaluation requests of the base design, one per operating point.
    bases: Vec<EvalRequest>,
    weights: Vec<f64>,
    /// In name order: the order of the optimisers' coordinates.
    variables: Vec<Variable>,
    pub(crate) objective: SummaryField,
    constraints: Vec<Constraint>,
    /// Extra constraint: an upper bound on a second objective (the front's sweep).
    pub(crate) epsilon: Option<Epsilon>,
    /// Summaries by point: the figures do not depend on the objective or the
    /// constraints asked of them.
    cache: Mutex<HashMap<Vec<u64>, Evaluated>>,
    /// Every design solved in the run, restored from its checkpoints.
    solved: Arc<Solved>,
    /// The periodic cycle state of every point solved cold since the last
    /// anchor, one per operating point: where the next anchor's start comes from.
    states: Mutex<HashMap<Vec<u64>, Starts>>,
    /// The starts of every solve while an iterate is anchored ([`Nlp::anchor`]):
    /// its periodic states from a cold solve (a function of the iterate alone);
    /// empty (cold) otherwise.
    anchor: Mutex<Arc<Starts>>,
    /// Warm starts on (the default); off, every solve starts cold.
    warm: bool,
    /// Set from outside to stop the run: every later evaluation fails.
    pub(crate) cancel: Option<Arc<AtomicBool>>,
}

impl RingProblem {
    /// The evaluation request of operating point `k` at the point u.
    fn request_at(&self, k: usize, u: &[f64]) -> EvalRequest {
        let mut req = self.bases[k].clone();
        let design = req.design.get_or_insert_with(DesignInput::default);
        for (v, &ui) in self.variables.iter().zip(u) {
            design.set(v.field, v.value(ui));
        }
        req
    }

    /// The summaries of every operating point at u: every evaluation of a point
    /// goes through here (through the cache, so that no design is solved twice;
    /// failing from the moment the run is cancelled).
    pub fn evaluate_point(&self, u: &[f64]) -> Result<Vec<SummaryOut>, Failure> {
        if self.cancelled() {
            return Err(Failure::Cancelled);
        }
        let key: Vec<u64> = u.iter().map(|v| v.to_bits()).collect();
        if let Some(r) = self.cache.lock().expect("cache").get(&key) {
            return r.clone();
        }
        let r = self.solve(u);
        self.solved.note(key.clone(), r.is_err());
        self.cache.lock().expect("cache").insert(key, r.clone());
        r
    }

    /// Solve the design u at every operating point, one after another, each
    /// from the anchor's state of that point (cold without an anchor); keep the
    /// states of a cold solve.
    fn solve(&self, u: &[f64]) -> Evaluated {
        let starts = Arc::clone(&self.anchor.lock().expect("anchor"));
        let (summaries, ends) = self.solve_from(u, &starts)?;
        if self.warm && starts.is_empty() {
            let key = u.iter().map(|v| v.to_bits()).collect();
            let mut states = self.states.lock().expect("states");
            // Bounded (the derivative-free methods and NSGA-II never anchor): a
            // state dropped here is solved again by `anchor`, the same state.
            if states.len() >= MAX_STORED_STATES {
                states.clear();
            }
            states.insert(key, ends);
        }
        Ok(summaries)
    }

    /// The summaries and end states of u at every operating point, from `starts`.
    fn solve_from(&self, u: &[f64], starts: &Starts) -> Result<(Vec<SummaryOut>, Starts), Failure> {
        let mut summaries = Vec::with_capacity(self.bases.len());
        let mut ends = Vec::with_capacity(self.bases.len());
        for k in 0..self.bases.len() {
            let start = starts.get(k).and_then(Option::as_ref);
            // No work limit (the run's budget is its evaluations); the run's
            // cancellation flag stops a solve within a step, so that a cancelled
            // job does not hold its slot for the rest of a slow solve.
            let mut budget = ringpack::cycle::Budget::unlimited();
            if let Some(flag) = &self.cancel {
                budget = budget.with_cancel(flag.clone());
            }
            let (resp, end) =
                ringpack::report::evaluate_with(&self.request_at(k, u), &budget, start).map_err(
                    |e| match e {
                        ringpack::report::EvalError::Input(e) => Failure::Input(e),
                        ringpack::report::EvalError::Cancelled => Failure::Cancelled,
                    },
                )?;
            // A result that is not valid is an artefact of the solve, not a value:
            // the evaluation fails (the line search backs off from it, NSGA-II and
            // the samples record it as infeasible).
            if !resp.diagnostics.valid {
                return Err(Failure::not_valid(&resp.diagnostics));
            }
            summaries.push(resp.summary);
            ends.push(end);
        }
        Ok((summaries, ends))
    }

    /// The weighted mean of a summary field over the operating points.
    pub(crate) fn mean(
        &self,
        summaries: &[SummaryOut],
        field: SummaryField,
    ) -> Result<f64, Failure> {
        let wsum: f64 = self.weights.iter().sum();
        let mut f = 0.0;
        for (s, w) in summaries.iter().zip(&self.weights) {
            f += w * figure(s, field)?;
        }
        Ok(f / wsum)
    }

    /// Objective and constraints of the summaries.
    fn values(&self, summaries: &[SummaryOut]) -> Result<Values, Failure> {
        let f = self.mean(summaries, self.objective)?;
        let mut ineq = Vec::new();
        for s in summaries {
            for c in &self.constraints {
                ineq.extend(c.scaled(figure(s, c.field)?));
            }
        }
        if let Some(e) = &self.epsilon {
            ineq.push((self.mean(summaries, e.field)? - e.level) / e.scale);
        }
        Ok(Values {
            f,
            ineq,
            eq: vec![],
        })
    }

    /// Values and summaries at u.
    pub(crate) fn run(&self, u: &[f64]) -> Result<(Values, Vec<SummaryOut>), Failure> {
        let s = self.evaluate_point(u)?;
        Ok((self.values(&s)?, s))
    }

    /// The weighted mean of `field` at u.
    pub(crate) fn mean_at(&self, u: &[f64], field: SummaryField) -> Option<f64> {
        self.mean(&self.evaluate_point(u).ok()?, field).ok()
    }

    /// Start every solve cold (`false`) or from the anchored iterate's periodic
    /// cycle (`true`, the default): for comparing the two.
    pub fn set_warm_starts(&mut self, on: bool) {
        self.warm = on;
    }

    /// Designs solved in the run so far (cache hits not counted; a resumed
    /// run's include those before its checkpoint).
    pub fn solved(&self) -> usize {
        self.solved.count()
    }

    /// Of [`RingProblem::solved`], those whose evaluation failed.
    pub fn failed(&self) -> usize {
        self.solved.failed()
    }

    /// The ledger of designs solved, for the run's checkpoints.
    pub(crate) fn ledger(&self) -> Arc<Solved> {
        Arc::clone(&self.solved)
    }

    /// The variables' bounds (butting raises the end gap's).
    pub fn variable_bounds(&self) -> BTreeMap<DesignField, [f64; 2]> {
        self.variables
            .iter()
            .map(|v| (v.field, [v.lower, v.upper]))
            .collect()
    }

    /// The design at u with its summaries, objective and constraints, or `None`
    /// where it cannot be evaluated.
    pub(crate) fn design_result(&self, u: &[f64]) -> Option<DesignResult> {
        let (v, summary) = self.run(u).ok()?;
        let design = resolve_deferred(&self.request_at(0, u)).ok()?.design;
        let viol = v.max_violation();
        Some(DesignResult {
            design,
            summary,
            feasible: viol <= super::FEASIBILITY_TOLERANCE,
            max_violation: viol,
        })
    }
}

impl Nlp for RingProblem {
    fn dim(&self) -> usize {
        self.variables.len()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0; self.dim()], vec![1.0; self.dim()])
    }
    fn n_ineq(&self) -> usize {
        let per: usize = self.constraints.iter().map(Constraint::count).sum();
        per * self.bases.len() + usize::from(self.epsilon.is_some())
    }
    fn n_eq(&self) -> usize {
        0
    }
    fn evaluate(&self, u: &[f64]) -> Result<Values, String> {
        self.run(u).map(|r| r.0).map_err(|e| e.to_string())
    }
    fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::SeqCst))
    }
    /// `Some(u)`: the iterate u's periodic states (from its cold solve) start
    /// every solve until `anchor(None)`; the other states are dropped. An
    /// iterate is a point solved cold since the last anchor (the start, or the
    /// point the line search accepted), except where its evaluation came from the
    /// cache: then it is solved cold here for its states. A sequential step of
    /// the optimiser, so the starts depend neither on the order or threads the
    /// solves run in, nor on whether the run was resumed from a checkpoint.
    fn anchor(&self, u: Option<&[f64]>) {
        if !self.warm {
            return;
        }
        let Some(u) = u else {
            *self.anchor.lock().expect("anchor") = Arc::new(Vec::new());
            return;
        };
        let key: Vec<u64> = u.iter().map(|v| v.to_bits()).collect();
        let stored = {
            let mut states = self.states.lock().expect("states");
            let s = states.remove(&key);
            states.clear();
            s
        };
        let starts = match stored {
            Some(s) => s,
            None => self
                .solve_from(u, &Vec::new())
                .map(|(_, ends)| ends)
                .unwrap_or_default(),
        };
        *self.anchor.lock().expect("anchor") = Arc::new(starts);
    }
}

/// Most points whose states are kept between two anchors (a line search takes a
/// handful).
const MAX_STORED_STATES: usize = 32;

/// One periodic cycle state per operating point (`None`: not periodic, or cold).
type Starts = Vec<Option<ringpack::cycle::CycleState>>;

/// The base evaluation request of each operating point (the request's preset,
/// design and solver), each checked; an error at a point of `operating_points`
/// names it.
fn base_requests(
    req: &OptimisationRequest,
    points: Vec<OperatingInput>,
) -> Result<Vec<EvalRequest>, InputError> {
    let mut bases = Vec::with_capacity(points.len());
    for (k, operating) in points.into_iter().enumerate() {
        let base = EvalRequest {
            preset: req.preset.clone(),
            design: Some(req.design.unwrap_or_default()),
            operating: Some(operating),
            solver: req.solver.clone(),
            include_traces: None,
        };
        resolve_deferred(&base).map_err(|mut e| {
            if req.operating_points.is_some() {
                if let Some(rest) = e.field.strip_prefix("operating.") {
                    e.field = format!("operating_points[{k}].{rest}");
                }
            }
            e
        })?;
        bases.push(base);
    }
    Ok(bases)
}

/// The variables in name order with their bounds: the request's, else from
/// practice ([`default_bounds`], the barrel's from the start's axial height).
fn variables(
    req: &OptimisationRequest,
    start: &ResolvedDesign,
) -> Result<Vec<Variable>, InputError> {
    let mut fields: Vec<DesignField> = req.variables.keys().copied().collect();
    fields.sort_by_key(|f| f.name());
    let b_mm = start.get(DesignField::AxialHeightMm);
    fields
        .into_iter()
        .map(|field| {
            let (dl, du) = default_bounds(field, b_mm);
            let b = req.variables[&field];
            let (lower, upper) = (b.min.unwrap_or(dl), b.max.unwrap_or(du));
            if !(lower.is_finite() && upper.is_finite() && lower < upper) {
                return Err(bad(
                    &format!("variables.{field}"),
                    Some(format!("[{lower}, {upper}]")),
                    "finite min < max",
                    format!("variables.{field}: min {lower} must be below max {upper}"),
                ));
            }
            Ok(Variable {
                field,
                lower,
                upper,
            })
        })
        .collect()
}

/// Thermal butting: the cold end gap must exceed the thermal closure of every
/// operating point by [`BUTTING_MARGIN_MM`], so the gap's lower bound is raised
/// to it (no evaluation is asked for a ring that butts). The closure is that of
/// a ring that surely does not butt, where the gap is narrowest (in `2d` it
/// follows the bore's taper).
fn raise_for_butting(bases: &[EvalRequest], gap: &mut Variable) -> Result<(), InputError> {
    let mut closure: f64 = 0.0;
    for base in bases {
        let mut r = base.clone();
        r.design
            .get_or_insert_with(DesignInput::default)
            .set(DesignField::EndGapMm, WIDE_END_GAP_MM);
        let res = resolve_deferred(&r)?;
        let narrowest = ringpack::cycle::circumferential::narrowest_end_gap(&res.case).0;
        closure = closure.max(WIDE_END_GAP_MM - narrowest * 1e3);
    }
    let floor = closure + BUTTING_MARGIN_MM;
    if floor >= gap.upper {
        let field = format!("variables.{}", gap.field);
        return Err(bad(
            &field,
            Some(format!("{}", gap.upper)),
            &format!("max above {floor} mm (thermal closure + margin)"),
            format!(
                "the ring butts at every cold end gap up to {field}.max = {} mm (closure \
                 {closure} mm)",
                gap.upper
            ),
        ));
    }
    gap.lower = gap.lower.max(floor);
    Ok(())
}

/// Each bound of each variable checked where the request enters: the design
/// `base` with the variable at that bound must be one the core accepts (the
/// ranges of `request::range`, and those that follow the preset and the face,
/// through the core's own check of a design), else the error names
/// `variables.<field>.min` or `.max` with the bound and the allowed range. The
/// barrel offset's range follows the face, so its bounds are checked at the
/// least axial height of the run.
fn check_bounds(base: &EvalRequest, variables: &[Variable]) -> Result<(), InputError> {
    let least_height = variables
        .iter()
        .find(|v| v.field == DesignField::AxialHeightMm)
        .map(|v| v.lower);
    for v in variables {
        for (end, value) in [("min", v.lower), ("max", v.upper)] {
            let mut r = base.clone();
            let design = r.design.get_or_insert_with(DesignInput::default);
            design.set(v.field, value);
            if let (DesignField::BarrelOffsetUm, Some(b)) = (v.field, least_height) {
                design.set(DesignField::AxialHeightMm, b);
            }
            if let Err(e) = resolve_deferred(&r) {
                return Err(bound_error(v.field, end, value, e));
            }
        }
    }
    Ok(())
}

/// The error of bound `end` (`min` or `max`) of variable `field` at `value`,
/// from the core's error `e` of the design there.
fn bound_error(field: DesignField, end: &str, value: f64, e: InputError) -> InputError {
    let path = format!("variables.{field}.{end}");
    if e.field == format!("design.{field}") {
        InputError {
            message: e.message.replacen(&e.field, &path, 1),
            field: path,
            ..e
        }
    } else {
        InputError {
            allowed: format!("a {field} at which {} is accepted ({})", e.field, e.allowed),
            message: format!(
                "{path} = {value}: the design there is refused: {}",
                e.message
            ),
            field: path,
            value: Some(value.to_string()),
        }
    }
}

/// Validate `req` and build its problem, with the scaled start.
pub fn build(req: &OptimisationRequest) -> Result<(RingProblem, Vec<f64>), InputError> {
    if req.variables.is_empty() {
        return Err(bad(
            "variables",
            None,
            "one or more design fields",
            "give at least one variable".into(),
        ));
    }
    let (points, weights): (Vec<OperatingInput>, Vec<f64>) =
        req.weighted_points()?.into_iter().unzip();
    let bases = base_requests(req, points)?;
    // The start design, resolved (every field) from the first point.
    let start = resolve_deferred(&bases[0])?.design;
    let mut variables = variables(req, &start)?;
    if let Some(gap) = variables
        .iter_mut()
        .find(|v| v.field == DesignField::EndGapMm)
    {
        raise_for_butting(&bases, gap)?;
    }
    check_bounds(&bases[0], &variables)?;
    for (k, c) in req.constraints.iter().enumerate() {
        if c.count() == 0 {
            return Err(bad(
                &format!("constraints[{k}]"),
                None,
                "min or max",
                format!("constraint on {} has neither min nor max", c.field),
            ));
        }
    }
    // The start, scaled and inside the bounds.
    let x0: Vec<f64> = variables
        .iter()
        .map(|v| ((start.get(v.field) - v.lower) / (v.upper - v.lower)).clamp(0.0, 1.0))
        .collect();
    let problem = RingProblem {
        bases,
        weights,
        variables,
        objective: req.objective(),
        constraints: req.constraints.clone(),
        epsilon: None,
        cache: Mutex::new(HashMap::new()),
        solved: Arc::default(),
        states: Mutex::new(HashMap::new()),
        anchor: Mutex::new(Arc::new(Vec::new())),
        warm: true,
        cancel: None,
    };
    Ok((problem, x0))
}
