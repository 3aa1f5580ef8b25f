//! The request of `ringpack optimise` (and of the HTTP optimisation job), typed:
//! the operating points, design and solver settings are the core's own input
//! types, the variables are keyed by [`DesignField`] and the objective and
//! constraints name [`SummaryField`]s, so that an unknown name is refused where
//! the request is parsed, with its JSON path. The checks that span fields are
//! [`OptimisationRequest::validate`] and the problem's build.

use ringpack::report::SummaryField;
use ringpack::request::{DesignField, DesignInput, InputError, OperatingInput, SolverInput};
use serde::de::{DeserializeSeed, Deserializer, Error as _, IntoDeserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The objective when the request names none.
pub const DEFAULT_OBJECTIVE: SummaryField = SummaryField::TotalLossPowerW;
/// The evaluation budget when the request gives none.
pub const DEFAULT_MAX_EVALUATIONS: usize = 400;
/// The evaluation budgets allowed.
pub const MAX_EVALUATIONS: std::ops::RangeInclusive<usize> = 10..=100_000;
/// The points a front may ask for.
pub const FRONT_POINTS: std::ops::RangeInclusive<usize> = 2..=50;
/// The operating points a drive cycle may have.
pub const OPERATING_POINTS: std::ops::RangeInclusive<usize> = 1..=20;

ringpack::object_only!(Bounds);

/// Bounds of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct Bounds {
    /// Lower bound (default: from practice).
    pub min: Option<f64>,
    /// Upper bound (default: from practice).
    pub max: Option<f64>,
}

/// A constraint on a summary field, applied at every operating point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct Constraint {
    /// Summary field, e.g. `blowby_l_per_min`.
    pub field: SummaryField,
    /// At least this.
    pub min: Option<f64>,
    /// At most this.
    pub max: Option<f64>,
}

impl Constraint {
    /// The scaled inequalities (c <= 0) of value `v`: (v - max) / max(|max|, 1)
    /// and (min - v) / max(|min|, 1), those whose limit is given, in that order.
    pub fn scaled(&self, v: f64) -> impl Iterator<Item = f64> {
        let over = self.max.map(|max| (v - max) / max.abs().max(1.0));
        let under = self.min.map(|min| (min - v) / min.abs().max(1.0));
        over.into_iter().chain(under)
    }

    /// How many inequalities [`Constraint::scaled`] gives.
    pub fn count(&self) -> usize {
        usize::from(self.max.is_some()) + usize::from(self.min.is_some())
    }
}

/// A two-objective front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct ParetoRequest {
    /// The two summary fields, both minimised.
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<SummaryField>, min_items = 2, max_items = 2))]
    pub objectives: [SummaryField; 2],
    /// Points of the front (2 to 50; the epsilon-constraint sweep's
    /// levels).
    pub points: usize,
    /// Reference point of the hypervolume (default: 5 % beyond the front's worst
    /// value of each objective).
    #[cfg_attr(feature = "openapi", schema(value_type = Option<Vec<f64>>, min_items = 2, max_items = 2))]
    pub reference: Option<[f64; 2]>,
}

/// Optimisation methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Sequential quadratic programming with finite-difference gradients (the
    /// default).
    #[default]
    Sqp,
    /// argmin's Nelder-Mead on the augmented Lagrangian (derivative-free).
    NelderMead,
    /// argmin's particle swarm on the augmented Lagrangian (derivative-free,
    /// seeded).
    ParticleSwarm,
    /// NSGA-II (heuropt), for `pareto`: a population front, seeded.
    Nsga2,
}

/// One operating point of a drive cycle: the operating point of an evaluation
/// with its `weight` beside its fields (`{"speed_rpm": 2000, "weight": 2}`).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct OperatingPoint {
    /// Weight in the drive cycle's mean (default 1; positive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub weight: Option<f64>,
    /// The operating point.
    #[serde(flatten)]
    pub operating: OperatingInput,
}

/// The name of the weight among an operating point's fields.
const WEIGHT: &str = "weight";

impl OperatingPoint {
    /// The weight, 1 when not given.
    pub fn weight(&self) -> f64 {
        self.weight.unwrap_or(1.0)
    }
}

impl<'de> Deserialize<'de> for OperatingPoint {
    /// The fields of [`OperatingInput`] (unknown ones refused, the JSON path of
    /// any error kept) and `weight`, in one object.
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(PointVisitor)
    }
}

struct PointVisitor;

impl<'de> Visitor<'de> for PointVisitor {
    type Value = OperatingPoint;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an operating point: the fields of `operating`, and `weight`")
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<OperatingPoint, A::Error> {
        let mut weight = None;
        let operating = OperatingInput::deserialize(serde::de::value::MapAccessDeserializer::new(
            WithoutWeight {
                map,
                weight: &mut weight,
            },
        ))?;
        Ok(OperatingPoint { weight, operating })
    }
}

/// The entries of an operating point but its weight, which it takes aside.
struct WithoutWeight<'a, A> {
    map: A,
    weight: &'a mut Option<f64>,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for WithoutWeight<'_, A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        let mut seed = Some(seed);
        while let Some(key) = self.map.next_key_seed(KeySeed(&mut seed))? {
            match key {
                Key::Weight if self.weight.is_some() => {
                    return Err(A::Error::duplicate_field(WEIGHT))
                }
                Key::Weight => *self.weight = Some(self.map.next_value()?),
                Key::Field(k) => return Ok(Some(k)),
            }
        }
        Ok(None)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }
}

/// A key of an operating point: the weight, or a field of [`OperatingInput`].
enum Key<K> {
    Weight,
    Field(K),
}

/// Reads a key as text (so that the JSON path of an error names it) and hands
/// any but the weight to the operating point's own key seed.
struct KeySeed<'a, K>(&'a mut Option<K>);

impl<'de, K: DeserializeSeed<'de>> DeserializeSeed<'de> for KeySeed<'_, K> {
    type Value = Key<K::Value>;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        let name = String::deserialize(d)?;
        if name == WEIGHT {
            return Ok(Key::Weight);
        }
        let seed = self
            .0
            .take()
            .ok_or_else(|| D::Error::custom("an operating point's key read twice"))?;
        seed.deserialize(IntoDeserializer::<D::Error>::into_deserializer(name))
            .map(Key::Field)
    }
}

/// A map key read as text first, so that the JSON path of an error names the
/// key (`variables.colour`), then as the `T` it names.
#[derive(PartialEq, Eq, PartialOrd, Ord)]
struct Named<T>(T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Named<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        T::deserialize(IntoDeserializer::<D::Error>::into_deserializer(name)).map(Named)
    }
}

/// A map keyed by names of `K` (an enum), each key read through [`Named`].
fn by_name<'de, D, K, V>(d: D) -> Result<BTreeMap<K, V>, D::Error>
where
    D: Deserializer<'de>,
    K: Deserialize<'de> + Ord,
    V: Deserialize<'de>,
{
    let named = BTreeMap::<Named<K>, V>::deserialize(d)?;
    Ok(named.into_iter().map(|(k, v)| (k.0, v)).collect())
}

/// The request of `ringpack optimise`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct OptimisationRequest {
    /// Preset (default `turnbull2021-si`).
    pub preset: Option<String>,
    /// One operating point (as in an evaluation request).
    pub operating: Option<OperatingInput>,
    /// Several (1 to 20), each with a `weight` (default 1).
    // An operating point's fields with `weight` beside them: an object (the
    // evaluation's OperatingInput refuses unknown fields, so an allOf with it
    // would refuse the weight).
    #[cfg_attr(feature = "openapi", schema(value_type = Option<Vec<Object>>))]
    pub operating_points: Option<Vec<OperatingPoint>>,
    /// The start, and the values of the fixed fields.
    pub design: Option<DesignInput>,
    /// Solver settings of every evaluation.
    pub solver: Option<SolverInput>,
    /// The variables: design fields with optional bounds.
    #[serde(deserialize_with = "by_name")]
    #[cfg_attr(feature = "openapi", schema(value_type = BTreeMap<String, Bounds>))]
    pub variables: BTreeMap<DesignField, Bounds>,
    /// Summary field to minimise (default `total_loss_power_w`; with `pareto`,
    /// unused).
    pub objective: Option<SummaryField>,
    /// Constraints on summary fields.
    #[serde(default)]
    pub constraints: Vec<Constraint>,
    /// A front of two objectives instead of one optimum.
    pub pareto: Option<ParetoRequest>,
    /// `sqp` (default).
    pub method: Option<Method>,
    /// Evaluation budget (default 400; 10 to 100000, and at least what the
    /// method's first step takes: 1 + 2n for an SQP run in n variables, that
    /// per point and end of an SQP front, 40 for NSGA-II). No method evaluates
    /// beyond it; a run it stops says so in its status.
    pub max_evaluations: Option<usize>,
    /// Seed of the stochastic methods (the SQP does not use it).
    pub seed: Option<u64>,
}

pub(crate) fn bad(
    field: &str,
    value: Option<String>,
    allowed: &str,
    message: String,
) -> InputError {
    InputError {
        field: field.to_string(),
        value,
        allowed: allowed.to_string(),
        message,
    }
}

/// The error of `method` where it does not go with the request's front: NSGA-II
/// without one, a derivative-free method with one.
pub(crate) fn method_error(method: Method) -> InputError {
    if method == Method::Nsga2 {
        bad(
            "method",
            Some("\"nsga2\"".into()),
            "sqp, nelder_mead or particle_swarm without pareto",
            "nsga2 finds a front: give pareto".into(),
        )
    } else {
        bad(
            "method",
            None,
            "sqp or nsga2 with pareto",
            "a front is found by sqp (epsilon-constraint) or nsga2".into(),
        )
    }
}

impl OptimisationRequest {
    /// The evaluation budget.
    pub fn budget(&self) -> usize {
        self.max_evaluations.unwrap_or(DEFAULT_MAX_EVALUATIONS)
    }

    /// The method.
    pub fn method(&self) -> Method {
        self.method.unwrap_or_default()
    }

    /// The objective.
    pub fn objective(&self) -> SummaryField {
        self.objective.unwrap_or(DEFAULT_OBJECTIVE)
    }

    /// The checks of the run's settings, before any evaluation: the budget, the
    /// method with or without a front, the front's points.
    pub fn validate(&self) -> Result<(), InputError> {
        let budget = self.budget();
        if !MAX_EVALUATIONS.contains(&budget) {
            let (lo, hi) = (MAX_EVALUATIONS.start(), MAX_EVALUATIONS.end());
            return Err(bad(
                "max_evaluations",
                Some(budget.to_string()),
                &format!("{lo} to {hi}"),
                format!("max_evaluations = {budget}: {lo} to {hi} allowed"),
            ));
        }
        if let (Method::Nsga2, None) | (Method::NelderMead | Method::ParticleSwarm, Some(_)) =
            (self.method(), &self.pareto)
        {
            return Err(method_error(self.method()));
        }
        if let Some(p) = &self.pareto {
            if !FRONT_POINTS.contains(&p.points) {
                let (lo, hi) = (FRONT_POINTS.start(), FRONT_POINTS.end());
                return Err(bad(
                    "pareto.points",
                    Some(p.points.to_string()),
                    &format!("{lo} to {hi}"),
                    format!("pareto.points = {}: {lo} to {hi} allowed", p.points),
                ));
            }
        }
        Ok(())
    }

    /// The operating points with their weights (one of weight 1 when the request
    /// gives `operating` or neither), checked: `operating` or `operating_points`,
    /// [`OPERATING_POINTS`] of them, positive finite weights.
    pub fn weighted_points(&self) -> Result<Vec<(OperatingInput, f64)>, InputError> {
        let points = match (&self.operating, &self.operating_points) {
            (Some(_), Some(_)) => {
                return Err(bad(
                    "operating_points",
                    None,
                    "operating or operating_points",
                    "give operating or operating_points, not both".into(),
                ))
            }
            (Some(o), None) => return Ok(vec![(o.clone(), 1.0)]),
            (None, None) => return Ok(vec![(OperatingInput::default(), 1.0)]),
            (None, Some(v)) => v,
        };
        if !OPERATING_POINTS.contains(&points.len()) {
            let (lo, hi) = (OPERATING_POINTS.start(), OPERATING_POINTS.end());
            return Err(bad(
                "operating_points",
                Some(points.len().to_string()),
                &format!("{lo} to {hi} points"),
                format!(
                    "operating_points has {} points; {lo} to {hi} allowed",
                    points.len()
                ),
            ));
        }
        points
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let w = p.weight();
                if w.is_finite() && w > 0.0 {
                    Ok((p.operating.clone(), w))
                } else {
                    Err(bad(
                        &format!("operating_points[{k}].{WEIGHT}"),
                        Some(w.to_string()),
                        "a positive number",
                        format!("operating_points[{k}].{WEIGHT} = {w} must be a positive number"),
                    ))
                }
            })
            .collect()
    }
}

ringpack::object_only!(Constraint, ParetoRequest, OptimisationRequest,);
