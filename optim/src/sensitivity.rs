//! Normalised sensitivities S = (x / f) df/dx of summary figures to the design
//! variables, by central differences with a relative step, each perturbed design
//! evaluated in parallel (rayon). Every evaluation is independent and
//! deterministic, so the result does not depend on the number of threads.

use rayon::prelude::*;
use ringpack::request::{parse, InputError};
use serde::Serialize;
use serde_json::Value;

/// The design fields a sensitivity can be taken to.
pub const DESIGN_FIELDS: &[&str] = &[
    "barrel_offset_um",
    "axial_height_mm",
    "tension_n",
    "end_gap_mm",
    "crown_height_um",
];

/// d ln f / d ln x of one summary field to one design field.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// Design field.
    pub variable: String,
    /// Summary field.
    pub output: String,
    /// Value of the design field at the base design.
    pub x: f64,
    /// Value of the output at the base design.
    pub f: f64,
    /// (x / f) df/dx by central differences.
    pub normalised: f64,
}

fn summary_value(v: &Value, field: &str) -> Option<f64> {
    v.get("summary")?.get(field)?.as_f64()
}

fn eval(req: &Value) -> Result<Value, InputError> {
    let resp = ringpack::report::evaluate(&req.to_string(), &|| 0.0)?;
    // A result that is not valid is not a value to difference.
    if !resp.diagnostics.valid {
        return Err(InputError {
            field: "request".into(),
            value: None,
            allowed: "a design whose evaluation is valid".into(),
            message: format!(
                "the evaluation is not valid ({} failed steps, {} steps whose friction \
                 aids the motion, orbit of {} cycles)",
                resp.diagnostics.failed_steps,
                resp.diagnostics.friction_aiding_steps,
                resp.diagnostics.orbit_cycles
            ),
        });
    }
    serde_json::to_value(resp).map_err(|e| InputError {
        field: String::new(),
        value: None,
        allowed: String::new(),
        message: e.to_string(),
    })
}

/// Sensitivities of `outputs` to `variables` at the design of `request` (an
/// evaluation request as JSON), with relative step `rel_step` (e.g. 0.02). A
/// design field at zero (a centred barrel) takes an absolute step of `rel_step`
/// in its own unit and reports df/dx * 1 unit / f instead.
pub fn sensitivities(
    request: &Value,
    variables: &[&str],
    outputs: &[&str],
    rel_step: f64,
) -> Result<Vec<Sensitivity>, InputError> {
    // Validate the request once, and read the resolved base design.
    parse(&request.to_string())?;
    let base = eval(request)?;
    let mut jobs = Vec::new();
    for var in variables {
        let x = base["design"][*var].as_f64().ok_or_else(|| InputError {
            field: format!("variables.{var}"),
            value: Some(var.to_string()),
            allowed: DESIGN_FIELDS.join(", "),
            message: format!(
                "{var} is not a design field; allowed: {}",
                DESIGN_FIELDS.join(", ")
            ),
        })?;
        let dx = if x != 0.0 {
            rel_step * x.abs()
        } else {
            rel_step
        };
        for sign in [-1.0, 1.0] {
            let mut r = request.clone();
            if r.get("design").is_none() {
                r["design"] = serde_json::json!({});
            }
            r["design"][*var] = serde_json::json!(x + sign * dx);
            jobs.push((var.to_string(), x, dx, sign, r));
        }
    }
    let results: Vec<Result<Value, InputError>> = jobs.par_iter().map(|j| eval(&j.4)).collect();
    let mut out = Vec::new();
    for (k, var) in variables.iter().enumerate() {
        let (lo, hi) = (&results[2 * k], &results[2 * k + 1]);
        let (lo, hi) = (
            lo.as_ref().map_err(|e| e.clone())?,
            hi.as_ref().map_err(|e| e.clone())?,
        );
        let (x, dx) = (jobs[2 * k].1, jobs[2 * k].2);
        for o in outputs {
            let f = summary_value(&base, o).ok_or_else(|| InputError {
                field: format!("outputs.{o}"),
                value: Some(o.to_string()),
                allowed: "a numeric summary field".into(),
                message: format!("{o} is not a numeric summary field"),
            })?;
            let fl = summary_value(lo, o).unwrap_or(f64::NAN);
            let fh = summary_value(hi, o).unwrap_or(f64::NAN);
            let dfdx = (fh - fl) / (2.0 * dx);
            let scale = if x != 0.0 { x } else { 1.0 };
            out.push(Sensitivity {
                variable: var.to_string(),
                output: o.to_string(),
                x,
                f,
                normalised: dfdx * scale / f,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tension_raises_fmep_and_thins_the_film() {
        let s = sensitivities(
            &serde_json::json!({}),
            &["tension_n"],
            &["fmep_kpa", "min_film_um"],
            0.05,
        )
        .unwrap();
        assert_eq!(s.len(), 2);
        assert!(s[0].normalised > 0.0, "{:?}", s[0]);
        assert!(s[1].normalised < 0.0, "{:?}", s[1]);
    }

    #[test]
    fn unknown_variable_is_an_error_naming_it() {
        let e =
            sensitivities(&serde_json::json!({}), &["colour"], &["fmep_kpa"], 0.05).unwrap_err();
        assert_eq!(e.field, "variables.colour");
    }
}
