//! The service's OpenAPI 3.1 document, generated: the request and response
//! bodies are the component schemas utoipa derives from the wire types (their
//! doc comments the descriptions, `deny_unknown_fields` as
//! `additionalProperties: false`), the routes are built here with utoipa's
//! builders, and every fixed range of [`ringpack::request::range::ALL`] (and the
//! few bounds that live beside their checks elsewhere) is written into the
//! schema's `minimum` and `maximum` by walking the document along the field's
//! path, so that the check and the schema read one constant. A path that does not
//! resolve is an error: the table and the types cannot drift apart.
//!
//! `openapi.yaml` at the workspace root is this document; a unit test fails when
//! they differ (`RINGPACK_BLESS=1 cargo test --release -p ringpack-api --bin
//! ringpack openapi` writes it again).

use crate::jobs::JobStatus;
use ringpack::request::range::{self, Range};
use ringpack::request::DesignField;
use ringpack::{EvalRequest, EvalResponse};
use ringpack_optim::ring::{request, OptimisationRequest, OptimisationResult};
use utoipa::openapi::path::{
    HttpMethod, OperationBuilder, Parameter, ParameterBuilder, ParameterIn, PathItem,
};
use utoipa::openapi::request_body::RequestBodyBuilder;
use utoipa::openapi::schema::{
    AllOfBuilder, ArrayBuilder, ArrayItems, ObjectBuilder, Schema, SchemaType, Type,
};
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityRequirement, SecurityScheme};
use utoipa::openapi::{
    ContentBuilder, HeaderBuilder, Info, OpenApi, PathsBuilder, Ref, RefOr, Required, Response,
    ResponseBuilder, ServerBuilder,
};
use utoipa::OpenApi as _;

/// The component schemas derived from the wire types (and all they contain).
#[derive(utoipa::OpenApi)]
#[openapi(components(schemas(
    EvalRequest,
    EvalResponse,
    OptimisationRequest,
    OptimisationResult,
    ringpack::presets::Preset
)))]
struct WireTypes;

const PROBLEM: &str = "application/problem+json";
const JSON: &str = "application/json";

/// The document.
pub fn document() -> Result<OpenApi, String> {
    let mut doc = WireTypes::openapi();
    doc.info = info();
    doc.servers = Some(vec![ServerBuilder::new()
        .url("http://127.0.0.1:8080")
        .build()]);
    doc.security = Some(vec![
        SecurityRequirement::default(),
        SecurityRequirement::new("bearer", Vec::<String>::new()),
    ]);
    doc.paths = paths();
    let components = doc.components.get_or_insert_with(Default::default);
    components
        .security_schemes
        .insert("bearer".into(), bearer());
    for (name, schema) in shared_schemas() {
        components.schemas.insert(name.into(), schema);
    }
    for (name, response) in shared_responses() {
        components.responses.insert(name.into(), RefOr::T(response));
    }
    bounds::apply(components)?;
    Ok(doc)
}

/// The document as YAML, as committed in `openapi.yaml`.
pub fn yaml() -> Result<String, String> {
    document()?.to_yaml().map_err(|e| e.to_string())
}

fn info() -> Info {
    let mut info = Info::new("ringpack", env!("CARGO_PKG_VERSION"));
    info.description = Some(
        "Piston top compression ring design: friction, sealing and emissions of a ring \
         design over a full engine cycle. Every error is RFC 9457 problem+json. \
         Optimisations run as jobs stored in the data directory; a restart resumes them."
            .into(),
    );
    info
}

fn bearer() -> SecurityScheme {
    SecurityScheme::Http(
        HttpBuilder::new()
            .scheme(HttpAuthScheme::Bearer)
            .description(Some(
                "Required on every route but /healthz when the service runs with \
                 RINGPACK_API_TOKENS.",
            ))
            .build(),
    )
}

// ---- schema helpers -------------------------------------------------------

fn component(name: &str) -> RefOr<Schema> {
    RefOr::Ref(Ref::from_schema_name(name))
}

fn typed(t: Type) -> ObjectBuilder {
    ObjectBuilder::new().schema_type(SchemaType::Type(t))
}

fn string() -> RefOr<Schema> {
    typed(Type::String).into()
}

fn date_time() -> RefOr<Schema> {
    typed(Type::String)
        .format(Some(utoipa::openapi::SchemaFormat::KnownFormat(
            utoipa::openapi::KnownFormat::DateTime,
        )))
        .into()
}

fn constant(value: &str) -> RefOr<Schema> {
    typed(Type::String).enum_values(Some([value])).into()
}

fn array_of(items: RefOr<Schema>) -> ArrayBuilder {
    ArrayBuilder::new().items(items)
}

/// An object with these properties, the first `required` of them required.
fn object(props: Vec<(&str, RefOr<Schema>)>, required: usize) -> ObjectBuilder {
    let mut b = typed(Type::Object);
    for (k, (name, schema)) in props.into_iter().enumerate() {
        b = b.property(name, schema);
        if k < required {
            b = b.required(name);
        }
    }
    b
}

fn any_described(description: &str) -> RefOr<Schema> {
    ObjectBuilder::new()
        .schema_type(SchemaType::AnyValue)
        .description(Some(description))
        .into()
}

// ---- shared components ----------------------------------------------------

/// Schemas the service writes without a Rust type of its own: the problem, the
/// job and its status (api/src/service.rs, api/src/jobs.rs).
fn shared_schemas() -> Vec<(&'static str, RefOr<Schema>)> {
    let problem = object(
        vec![
            ("type", described(string(), "/problems/<kind>")),
            ("title", string()),
            ("status", typed(Type::Integer).into()),
            ("detail", string()),
            (
                "field",
                described(string(), "JSON path of the offending input"),
            ),
            (
                "value",
                any_described("The offending value, when there is one"),
            ),
            ("allowed", any_described("The allowed range or set")),
        ],
        4,
    );
    let status = typed(Type::String).enum_values(Some(JOB_STATUSES.to_vec()));
    let job = object(
        vec![
            ("id", string()),
            ("status", component("JobStatus")),
            ("created_at", date_time()),
            ("updated_at", date_time()),
            ("progress", any_described("The last progress event")),
            (
                "result",
                RefOr::T(Schema::OneOf(
                    utoipa::openapi::OneOfBuilder::new()
                        .item(typed(Type::Null))
                        .item(component("OptimisationResult"))
                        .description(Some("The optimisation result when succeeded"))
                        .build(),
                )),
            ),
            (
                "error",
                ObjectBuilder::new()
                    .schema_type(SchemaType::from_iter([Type::String, Type::Null]))
                    .into(),
            ),
        ],
        4,
    );
    vec![
        ("Problem", problem.into()),
        ("JobStatus", status.into()),
        ("Job", job.into()),
    ]
}

/// The states of a job.
const JOB_STATUSES: [&str; 5] = [
    JobStatus::Queued.name(),
    JobStatus::Running.name(),
    JobStatus::Succeeded.name(),
    JobStatus::Failed.name(),
    JobStatus::Cancelled.name(),
];

fn described(schema: RefOr<Schema>, description: &str) -> RefOr<Schema> {
    match schema {
        RefOr::T(Schema::Object(mut o)) => {
            o.description = Some(description.into());
            RefOr::T(Schema::Object(o))
        }
        other => other,
    }
}

fn shared_responses() -> Vec<(&'static str, Response)> {
    let problem = |d: &str| {
        ResponseBuilder::new().description(d).content(
            PROBLEM,
            ContentBuilder::new()
                .schema(Some(component("Problem")))
                .build(),
        )
    };
    let job = object(
        vec![
            ("id", string()),
            ("status", constant(JobStatus::Cancelled.name())),
            ("progress", any_described("The last progress event")),
            ("created_at", date_time()),
            ("updated_at", date_time()),
        ],
        2,
    );
    let cancelled = AllOfBuilder::new()
        .item(component("Problem"))
        .item(object(vec![("job", job.into())], 1));
    let retry = HeaderBuilder::new().schema(typed(Type::Integer)).build();
    vec![
        ("Problem", problem("An RFC 9457 problem.").build()),
        (
            "Cancelled",
            ResponseBuilder::new()
                .description(
                    "The optimisation was cancelled (DELETE); the problem's `job` carries its \
                     id, status, last progress and times.",
                )
                .content(
                    PROBLEM,
                    ContentBuilder::new().schema(Some(cancelled)).build(),
                )
                .build(),
        ),
        (
            "Busy",
            problem(
                "Every worker is busy, or the store is (a lock held past its timeout, failed \
                 I/O) and nothing was kept; retry after the given seconds.",
            )
            .header("Retry-After", retry.clone())
            .build(),
        ),
        (
            "StoreFull",
            problem(
                "507: the store's filesystem is full and nothing was kept (no evaluation is \
                 answered that is not stored); retry after the given seconds.",
            )
            .header("Retry-After", retry)
            .build(),
        ),
    ]
}

// ---- paths ----------------------------------------------------------------

fn json_response(description: &str, schema: impl Into<RefOr<Schema>>) -> ResponseBuilder {
    ResponseBuilder::new()
        .description(description)
        .content(JSON, ContentBuilder::new().schema(Some(schema)).build())
}

fn response_ref(name: &str) -> RefOr<Response> {
    RefOr::Ref(Ref::from_response_name(name))
}

/// An operation with its id, summary, success response and error responses
/// (status, shared response name).
fn operation(
    id: &str,
    summary: &str,
    ok: (&str, ResponseBuilder),
    errors: &[(&str, &str)],
) -> OperationBuilder {
    let mut op = OperationBuilder::new()
        .operation_id(Some(id))
        .summary(Some(summary))
        .response(ok.0, ok.1.build());
    for (status, name) in errors {
        op = op.response(*status, response_ref(name));
    }
    op
}

fn json_body(
    schema: impl Into<RefOr<Schema>>,
) -> Option<utoipa::openapi::request_body::RequestBody> {
    Some(
        RequestBodyBuilder::new()
            .required(Some(Required::True))
            .content(JSON, ContentBuilder::new().schema(Some(schema)).build())
            .build(),
    )
}

fn path_param(name: &str, schema: RefOr<Schema>) -> Parameter {
    ParameterBuilder::new()
        .name(name)
        .parameter_in(ParameterIn::Path)
        .required(Required::True)
        .schema(Some(schema))
        .build()
}

fn item(method: HttpMethod, op: OperationBuilder) -> PathItem {
    PathItem::new(method, op.build())
}

fn paths() -> utoipa::openapi::Paths {
    let id = || path_param("id", string());
    let with_id = |mut p: PathItem, extra: Vec<Parameter>| {
        let mut params = vec![id()];
        params.extend(extra);
        p.parameters = Some(params);
        p
    };
    let mut jobs = item(HttpMethod::Post, submit_optimisation());
    jobs.get = Some(list_optimisations().build());
    let mut job = item(HttpMethod::Get, get_optimisation());
    job.delete = Some(cancel_optimisation().build());
    let last_event = ParameterBuilder::new()
        .name("Last-Event-ID")
        .parameter_in(ParameterIn::Header)
        .required(Required::False)
        .schema(Some(
            typed(Type::Integer)
                .minimum(Some(0))
                .maximum(Some(i64::MAX)),
        ))
        .build();
    PathsBuilder::new()
        .path("/healthz", item(HttpMethod::Get, healthz()))
        .path("/metrics", item(HttpMethod::Get, metrics()))
        .path("/v1/presets", item(HttpMethod::Get, list_presets()))
        .path("/v1/presets/{name}", item(HttpMethod::Get, get_preset()))
        .path("/v1/evaluations", item(HttpMethod::Post, evaluate()))
        .path(
            "/v1/evaluations/batch",
            item(HttpMethod::Post, evaluate_batch()),
        )
        .path(
            "/v1/evaluations/{id}",
            with_id(item(HttpMethod::Get, get_evaluation()), vec![]),
        )
        .path("/v1/optimisations", jobs)
        .path("/v1/optimisations/{id}", with_id(job, vec![]))
        .path(
            "/v1/optimisations/{id}/events",
            with_id(item(HttpMethod::Get, events()), vec![last_event]),
        )
        .build()
}

fn healthz() -> OperationBuilder {
    let body = object(
        vec![
            ("status", constant("ok")),
            ("workers", typed(Type::Integer).minimum(Some(1)).into()),
            ("workers_busy", typed(Type::Integer).minimum(Some(0)).into()),
        ],
        3,
    );
    operation(
        "healthz",
        "Liveness, and how many workers are busy.",
        ("200", json_response("The service runs.", body)),
        &[],
    )
}

fn metrics() -> OperationBuilder {
    let text = ResponseBuilder::new()
        .description("Prometheus exposition format 0.0.4.")
        .content(
            "text/plain",
            ContentBuilder::new().schema(Some(string())).build(),
        );
    operation(
        "metrics",
        "Counters and gauges in the Prometheus text format.",
        ("200", text),
        &[],
    )
}

fn preset_name() -> RefOr<Schema> {
    typed(Type::String)
        .enum_values(Some(ringpack::presets::PRESET_NAMES.to_vec()))
        .into()
}

fn list_presets() -> OperationBuilder {
    let body = object(vec![("presets", array_of(component("Preset")).into())], 1);
    operation(
        "listPresets",
        "The built-in engines with their defaults and data sources.",
        ("200", json_response("Every preset.", body)),
        &[],
    )
}

fn get_preset() -> OperationBuilder {
    operation(
        "getPreset",
        "One preset.",
        ("200", json_response("The preset.", component("Preset"))),
        &[("404", "Problem")],
    )
    .parameter(path_param("name", preset_name()))
}

fn evaluate() -> OperationBuilder {
    let ok = json_response(
        "Summary, diagnostics and (when asked for) traces. The store keeps the request \
         and the response; Content-Location names them.",
        component("EvalResponse"),
    )
    .header(
        "Content-Location",
        HeaderBuilder::new()
            .description(Some(
                "The stored evaluation, /v1/evaluations/{id}, committed before the answer.",
            ))
            .schema(typed(Type::String))
            .build(),
    );
    operation(
        "evaluate",
        "Evaluate one design over a full engine cycle (the request of `ringpack eval`).",
        ("200", ok),
        &[
            ("400", "Problem"),
            ("413", "Problem"),
            ("415", "Problem"),
            ("422", "Problem"),
            ("503", "Busy"),
            ("504", "Problem"),
            ("507", "StoreFull"),
        ],
    )
    .description(Some(EVALUATION_CHECKS))
    .request_body(json_body(component("EvalRequest")))
}

/// What the evaluation request's schema cannot say (checked by the service).
const EVALUATION_CHECKS: &str = "Every part of the request is optional, each field \
    defaulting from the preset (null is the same as absent). The schema gives each field's \
    type and its fixed range; what a schema cannot say is checked by the service and \
    refused with 422 naming the field: ranges that depend on the preset or on other fields \
    (the barrel offset within 90 % of the face, the end gap below 5 % of the bore's \
    circumference, a ring that butts when hot, the spark-ignition emission inputs only on a \
    spark-ignition preset, the AFR range of the preset's fuel, `afr` and \
    `equivalence_ratio` not both, deactivated cylinders fewer than the cylinders, traces of \
    equal length (3 to 100000 points) ascending within one cycle, a complete set of oil \
    viscosity constants; `operating.bore_distortion`, `solver.circumferential_nodes` and \
    `solver.film_2d_crank_deg` only with `solver.fidelity` = 2d, each distortion order \
    once, at least 4 film stations per wavelength of the highest order, the 2d crank angles \
    within one cycle, a hot end gap that stays open where the 2d bore's thermal taper \
    narrows it), and a work estimate above the service's `--max-work`.";

/// What the optimisation request's schema cannot say (checked by the service).
const OPTIMISATION_CHECKS: &str = "As in an evaluation, what depends on other fields is \
    checked by the service (422): constraint fields and the objective that name numeric \
    summary fields, bounds inside the design ranges, min below max, `operating` or \
    `operating_points` (1 to 20, each weight positive) not both, `pareto` (2 to 50 points) \
    with `sqp` or `nsga2` only, `max_evaluations` 10 to 100000 and at least what the \
    method's first step takes (1 + 2n evaluations for an SQP run in n variables, that for \
    each point and end of an SQP front, 40 for NSGA-II).";

fn evaluate_batch() -> OperationBuilder {
    let requests = array_of(component("EvalRequest"))
        .min_items(Some(1))
        .max_items(Some(crate::wire::MAX_BATCH));
    let body = object(vec![("requests", requests.into())], 1).additional_properties(Some(
        utoipa::openapi::schema::AdditionalProperties::FreeForm(false),
    ));
    let status = typed(Type::Integer).enum_values(Some([200, 422]));
    let result = object(
        vec![
            ("status", status.into()),
            (
                "location",
                described(
                    string(),
                    "The stored evaluation, /v1/evaluations/{id} (status 200)",
                ),
            ),
            ("response", component("EvalResponse")),
            ("problem", component("Problem")),
        ],
        1,
    );
    let ok = object(vec![("results", array_of(result.into()).into())], 1);
    operation(
        "evaluateBatch",
        "Evaluate many designs in parallel (sweeps from design tools).",
        (
            "200",
            json_response("One result per request, in order; each its own status.", ok),
        ),
        &[
            ("400", "Problem"),
            ("413", "Problem"),
            ("415", "Problem"),
            ("422", "Problem"),
            ("503", "Busy"),
            ("504", "Problem"),
            ("507", "StoreFull"),
        ],
    )
    .request_body(json_body(body))
}

fn get_evaluation() -> OperationBuilder {
    let body = object(
        vec![
            (
                "id",
                described(
                    string(),
                    "Opaque (a UUIDv7; the number of one stored before ids were opaque)",
                ),
            ),
            ("request", component("EvalRequest")),
            ("response", component("EvalResponse")),
            ("created_at", date_time()),
        ],
        4,
    );
    operation(
        "getEvaluation",
        "A stored evaluation (of the token), its request and response.",
        (
            "200",
            json_response("The evaluation as it was answered.", body),
        ),
        &[("404", "Problem")],
    )
}

fn submit_optimisation() -> OperationBuilder {
    let body = object(
        vec![
            ("id", string()),
            ("status", constant(JobStatus::Queued.name())),
        ],
        2,
    );
    let ok = json_response("Queued; its URL in Location.", body).header(
        "Location",
        HeaderBuilder::new().schema(typed(Type::String)).build(),
    );
    operation(
        "submitOptimisation",
        "Queue an optimisation (the request of `ringpack optimise`); it survives restarts.",
        ("202", ok),
        &[
            ("400", "Problem"),
            ("401", "Problem"),
            ("413", "Problem"),
            ("415", "Problem"),
            ("422", "Problem"),
            ("429", "Busy"),
            ("503", "Busy"),
            ("507", "StoreFull"),
        ],
    )
    .description(Some(OPTIMISATION_CHECKS))
    .request_body(json_body(component("OptimisationRequest")))
}

fn list_optimisations() -> OperationBuilder {
    let entry = object(
        vec![
            ("id", string()),
            ("status", component("JobStatus")),
            ("created_at", date_time()),
            ("updated_at", date_time()),
        ],
        4,
    );
    let body = object(vec![("optimisations", array_of(entry.into()).into())], 1);
    operation(
        "listOptimisations",
        "Every optimisation (of the token), newest first.",
        ("200", json_response("The jobs.", body)),
        &[],
    )
}

fn get_optimisation() -> OperationBuilder {
    operation(
        "getOptimisation",
        "One optimisation, its progress and (when done) its result.",
        ("200", json_response("The job.", component("Job"))),
        &[("404", "Problem"), ("410", "Cancelled")],
    )
}

fn cancel_optimisation() -> OperationBuilder {
    let body = object(
        vec![
            ("id", string()),
            ("status", constant(JobStatus::Cancelled.name())),
        ],
        2,
    );
    operation(
        "cancelOptimisation",
        "Cancel a queued or running optimisation. It is gone from then on (410), its \
         problem saying it was cancelled; the list still shows it.",
        ("200", json_response("Cancelled.", body)),
        &[
            ("404", "Problem"),
            ("409", "Problem"),
            ("410", "Cancelled"),
            ("503", "Busy"),
            ("507", "StoreFull"),
        ],
    )
}

fn events() -> OperationBuilder {
    let event = object(
        vec![
            ("id", typed(Type::String).pattern(Some("^[0-9]+$")).into()),
            ("data", typed(Type::String).content_media_type(JSON).into()),
            ("event", string()),
        ],
        2,
    );
    let ok = ResponseBuilder::new()
        .description(
            "An event stream; each event's data is a JSON object (status, or run, iteration \
             and objective; done true on the last).",
        )
        .content(
            "text/event-stream",
            ContentBuilder::new().schema(Some(event)).build(),
        );
    operation(
        "optimisationEvents",
        "Server-sent events of the job's progress, each with its sequence number as id; a \
         reconnect with Last-Event-ID replays what it missed. The stream ends when the job \
         is done.",
        ("200", ok),
        &[("400", "Problem"), ("404", "Problem"), ("410", "Cancelled")],
    )
}

// ---- ranges -----------------------------------------------------------------

mod bounds {
    //! The fixed ranges written into the component schemas.

    use super::*;
    use ringpack::emissions::shayler;
    use utoipa::openapi::Components;

    /// Bounds checked beside their models rather than in `range::ALL`, each read
    /// from the constant its check reads.
    fn other_ranges() -> Vec<(&'static str, (f64, f64))> {
        vec![
            ("operating.equivalence_ratio", shayler::PHI_RANGE),
            ("operating.mbtd_deg", shayler::MBTD_RANGE_DEG),
            ("operating.egr_percent", shayler::EGR_RANGE_PERCENT),
            (
                "operating.residual_gas_fraction",
                shayler::BURNT_GAS_FRACTION_RANGE,
            ),
        ]
    }

    /// Bounds on the integer `o` from an inclusive count range.
    fn count(s: &mut Schema, r: std::ops::RangeInclusive<usize>) -> bool {
        match s {
            Schema::Object(o) => {
                o.minimum = Some(utoipa::Number::Int(*r.start() as isize));
                o.maximum = Some(utoipa::Number::Int(*r.end() as isize));
                true
            }
            _ => false,
        }
    }

    /// Fields whose range holds at more places than its table entry names: the
    /// liner temperature is a number, or `{top, bottom}`, or a table.
    const ALSO_AT: &[(&str, &[&str])] = &[(
        "operating.liner_temperature_c",
        &[
            "operating.liner_temperature_c.top",
            "operating.liner_temperature_c.bottom",
            "operating.liner_temperature_c.temperature[]",
        ],
    )];

    /// The roots the request paths start at: an evaluation, and an optimisation
    /// (whose design, operating point and solver are an evaluation's).
    const ROOTS: &[&str] = &["EvalRequest", "OptimisationRequest"];

    /// A step inside one component schema.
    #[derive(Debug, Clone, Copy)]
    pub(super) enum Step<'a> {
        Property(&'a str),
        Items,
        Variant(usize),
    }

    /// A schema inside a component: its name and the steps from its root.
    pub(super) type Place<'a> = (String, Vec<Step<'a>>);

    /// Apply every range; an error names a path that does not resolve.
    pub fn apply(c: &mut Components) -> Result<(), String> {
        let mut all: Vec<(&str, f64, f64)> = range::ALL
            .iter()
            .map(|r: &Range| (r.field, r.min, r.max))
            .collect();
        for (field, (lo, hi)) in other_ranges() {
            all.push((field, lo, hi));
        }
        for (field, lo, hi) in all.clone() {
            for (main, also) in ALSO_AT {
                if *main == field {
                    all.extend(also.iter().map(|p| (*p, lo, hi)));
                }
            }
        }
        for (field, lo, hi) in all {
            let leaves: Vec<Place> = resolve_field(c, field)?
                .iter()
                .flat_map(|(name, steps)| numeric_leaves(c, name, steps))
                .collect();
            if leaves.is_empty() {
                return Err(format!("range field {field} is not a number in the schema"));
            }
            for (name, steps) in leaves {
                set_bounds(c, &name, &steps, lo, hi)?;
            }
        }
        shapes(c)
    }

    /// The enums and sizes that the checks read from constants: the preset and
    /// oil names, the bore's distortion orders, the optimisation's variables.
    fn shapes(c: &mut Components) -> Result<(), String> {
        let names = |list: &[&str], null: bool| {
            let mut v: Vec<serde_json::Value> = list.iter().map(|n| (*n).into()).collect();
            if null {
                v.push(serde_json::Value::Null);
            }
            Some(v)
        };
        for root in ROOTS {
            edit(c, root, "preset", |s| match s {
                Schema::Object(o) => {
                    o.enum_values = names(ringpack::presets::PRESET_NAMES, true);
                    true
                }
                _ => false,
            })?;
        }
        edit(c, ROOTS[0], "operating.oil", |s| match s {
            Schema::Object(o) if o.schema_type == SchemaType::Type(Type::String) => {
                o.enum_values = names(ringpack::presets::OIL_NAMES, false);
                true
            }
            _ => false,
        })?;
        edit(c, ROOTS[0], "operating.bore_distortion", |s| match s {
            Schema::Array(a) => {
                a.max_items = Some(ringpack::request::MAX_BORE_ORDERS);
                true
            }
            _ => false,
        })?;
        edit(c, ROOTS[1], "max_evaluations", |s| {
            count(s, request::MAX_EVALUATIONS)
        })?;
        edit(c, ROOTS[1], "pareto.points", |s| {
            count(s, request::FRONT_POINTS)
        })?;
        // A u64: utoipa writes `format: int64`, whose range ends at i64::MAX.
        edit(c, ROOTS[1], "seed", |s| match s {
            Schema::Object(o) => {
                o.format = None;
                o.maximum = Some(utoipa::Number::UInt(u64::MAX as usize));
                true
            }
            _ => false,
        })?;
        edit(c, ROOTS[1], "operating_points", |s| match s {
            Schema::Array(a) => {
                a.min_items = Some(*request::OPERATING_POINTS.start());
                a.max_items = Some(*request::OPERATING_POINTS.end());
                true
            }
            _ => false,
        })?;
        edit(c, ROOTS[1], "variables", |s| match s {
            Schema::Object(o) => {
                let fields: Vec<&str> = DesignField::ALL.iter().map(|f| f.name()).collect();
                o.min_properties = Some(1);
                o.property_names = Some(Box::new(
                    typed(Type::String).enum_values(Some(fields)).build().into(),
                ));
                true
            }
            _ => false,
        })
    }

    /// Apply `f` to every schema `field` leads to from component `root` (the
    /// alternatives of a union each); an error if it applies to none.
    fn edit(
        c: &mut Components,
        root: &str,
        field: &str,
        mut f: impl FnMut(&mut Schema) -> bool,
    ) -> Result<(), String> {
        let places = walk(c, root.to_string(), Vec::new(), &segments(field));
        let mut applied = false;
        for (name, steps) in places {
            if let Some(RefOr::T(s)) = at_mut(c, &name, &steps) {
                applied |= f(s);
            }
        }
        if applied {
            Ok(())
        } else {
            Err(format!(
                "{root}.{field} does not resolve to the schema it constrains"
            ))
        }
    }

    /// The places `field` names under every root; an error if it resolves under
    /// none (an evaluation-only field need not be in the optimisation request).
    pub(super) fn resolve_field<'a>(
        c: &Components,
        field: &'a str,
    ) -> Result<Vec<Place<'a>>, String> {
        let segments = segments(field);
        let mut out = Vec::new();
        for root in ROOTS {
            out.extend(walk(c, root.to_string(), Vec::new(), &segments));
        }
        if out.is_empty() {
            return Err(format!(
                "range field {field} does not resolve in the schema of {}",
                ROOTS[0]
            ));
        }
        if walk(c, ROOTS[0].to_string(), Vec::new(), &segments).is_empty() {
            return Err(format!("range field {field} is not in {}", ROOTS[0]));
        }
        Ok(out)
    }

    /// `a.b[].c` as `[a, b, [], c]` (`[]` for the items of an array).
    fn segments(field: &str) -> Vec<&str> {
        let mut out = Vec::new();
        for part in field.split('.') {
            match part.strip_suffix("[]") {
                Some(name) => {
                    out.push(name);
                    out.push("[]");
                }
                None => out.push(part),
            }
        }
        out
    }

    /// The schema at `steps` inside component `name`.
    fn at<'s>(c: &'s Components, name: &str, steps: &[Step]) -> Option<&'s RefOr<Schema>> {
        let mut node = c.schemas.get(name)?;
        for s in steps {
            node = match (node, s) {
                (RefOr::T(Schema::Object(o)), Step::Property(p)) => o.properties.get(*p)?,
                (RefOr::T(Schema::Array(a)), Step::Items) => match &a.items {
                    ArrayItems::RefOrSchema(b) => b,
                    ArrayItems::False => return None,
                },
                (RefOr::T(Schema::OneOf(o)), Step::Variant(i)) => o.items.get(*i)?,
                (RefOr::T(Schema::AnyOf(o)), Step::Variant(i)) => o.items.get(*i)?,
                (RefOr::T(Schema::AllOf(o)), Step::Variant(i)) => o.items.get(*i)?,
                _ => return None,
            };
        }
        Some(node)
    }

    fn variants(s: &Schema) -> Option<&[RefOr<Schema>]> {
        match s {
            Schema::OneOf(o) => Some(&o.items),
            Schema::AnyOf(o) => Some(&o.items),
            Schema::AllOf(o) => Some(&o.items),
            _ => None,
        }
    }

    fn ref_name(r: &Ref) -> Option<String> {
        r.ref_location
            .strip_prefix("#/components/schemas/")
            .map(str::to_string)
    }

    /// Every place the remaining `segments` lead to from (`name`, `steps`),
    /// through references and the alternatives of a union.
    fn walk<'a>(
        c: &Components,
        name: String,
        steps: Vec<Step<'a>>,
        segments: &[&'a str],
    ) -> Vec<Place<'a>> {
        let Some(node) = at(c, &name, &steps) else {
            return Vec::new();
        };
        if let RefOr::Ref(r) = node {
            return ref_name(r).map_or_else(Vec::new, |n| walk(c, n, Vec::new(), segments));
        }
        let RefOr::T(schema) = node else {
            return Vec::new();
        };
        if let Some(vs) = variants(schema) {
            return (0..vs.len())
                .flat_map(|i| {
                    let mut s = steps.clone();
                    s.push(Step::Variant(i));
                    walk(c, name.clone(), s, segments)
                })
                .collect();
        }
        let Some((first, rest)) = segments.split_first() else {
            return vec![(name, steps)];
        };
        let step = match (schema, *first) {
            (Schema::Array(_), "[]") => Step::Items,
            (Schema::Object(o), p) if o.properties.contains_key(p) => Step::Property(p),
            _ => return Vec::new(),
        };
        let mut s = steps;
        s.push(step);
        walk(c, name, s, rest)
    }

    fn is_numeric(t: &SchemaType) -> bool {
        let num = |t: &Type| matches!(t, Type::Number | Type::Integer);
        match t {
            SchemaType::Type(t) => num(t),
            SchemaType::Array(ts) => ts.iter().any(num),
            SchemaType::AnyValue => false,
        }
    }

    /// The numeric schemas at a resolved place (itself, or the number among the
    /// alternatives of a union there).
    fn numeric_leaves<'a>(c: &Components, name: &str, steps: &[Step<'a>]) -> Vec<Place<'a>> {
        match at(c, name, steps) {
            Some(RefOr::T(Schema::Object(o))) if is_numeric(&o.schema_type) => {
                vec![(name.to_string(), steps.to_vec())]
            }
            Some(RefOr::T(s)) => variants(s).map_or_else(Vec::new, |vs| {
                (0..vs.len())
                    .flat_map(|i| {
                        let mut st = steps.to_vec();
                        st.push(Step::Variant(i));
                        numeric_leaves(c, name, &st)
                    })
                    .collect()
            }),
            _ => Vec::new(),
        }
    }

    fn at_mut<'s>(
        c: &'s mut Components,
        name: &str,
        steps: &[Step],
    ) -> Option<&'s mut RefOr<Schema>> {
        let mut node = c.schemas.get_mut(name)?;
        for s in steps {
            node = match (node, s) {
                (RefOr::T(Schema::Object(o)), Step::Property(p)) => o.properties.get_mut(*p)?,
                (RefOr::T(Schema::Array(a)), Step::Items) => match &mut a.items {
                    ArrayItems::RefOrSchema(b) => b,
                    ArrayItems::False => return None,
                },
                (RefOr::T(Schema::OneOf(o)), Step::Variant(i)) => o.items.get_mut(*i)?,
                (RefOr::T(Schema::AnyOf(o)), Step::Variant(i)) => o.items.get_mut(*i)?,
                (RefOr::T(Schema::AllOf(o)), Step::Variant(i)) => o.items.get_mut(*i)?,
                _ => return None,
            };
        }
        Some(node)
    }

    /// `minimum` and `maximum` of the number at the place; integer bounds for an
    /// integer field.
    fn set_bounds(
        c: &mut Components,
        name: &str,
        steps: &[Step],
        lo: f64,
        hi: f64,
    ) -> Result<(), String> {
        let Some(RefOr::T(Schema::Object(o))) = at_mut(c, name, steps) else {
            return Err(format!("{name} {steps:?} is not a number"));
        };
        let integer = match &o.schema_type {
            SchemaType::Type(t) => *t == Type::Integer,
            SchemaType::Array(ts) => ts.contains(&Type::Integer),
            SchemaType::AnyValue => false,
        };
        let number = |v: f64| {
            if integer {
                utoipa::Number::Int(v as isize)
            } else {
                utoipa::Number::Float(v)
            }
        };
        o.minimum = Some(number(lo));
        o.maximum = Some(number(hi));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const COMMITTED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../openapi.yaml");

    #[test]
    fn a_range_whose_field_is_not_in_the_schema_is_an_error() {
        let mut doc = WireTypes::openapi();
        let c = doc.components.as_mut().expect("components");
        assert!(bounds::resolve_field(c, "design.tension_n").is_ok());
        for bad in [
            "design.tension",
            "operating.bore_distortion.order",
            "solver[]",
        ] {
            assert!(bounds::resolve_field(c, bad).is_err(), "{bad}");
        }
        bounds::apply(c).expect("every range resolves");
        let integer = |name: &str, field: &str| {
            let s = serde_json::to_value(&c.schemas[name]).expect("json");
            s["properties"][field].clone()
        };
        let nodes = integer("SolverInput", "axial_nodes");
        assert_eq!(nodes["minimum"], serde_json::json!(11));
        assert!(nodes["minimum"].is_u64(), "{nodes}");
        let tension = integer("DesignInput", "tension_n");
        assert_eq!(tension["maximum"].as_f64(), Some(range::TENSION_N.max));
        assert_eq!(tension["minimum"].as_f64(), Some(range::TENSION_N.min));
    }

    #[test]
    fn openapi_yaml_is_the_generated_document() {
        let generated = yaml().expect("the document");
        if std::env::var_os("RINGPACK_BLESS").is_some() {
            std::fs::write(COMMITTED, &generated).expect("write openapi.yaml");
            return;
        }
        let committed = std::fs::read_to_string(COMMITTED).unwrap_or_default();
        assert!(
            committed == generated,
            "openapi.yaml differs from the document generated from the types; write it \
             again with `RINGPACK_BLESS=1 cargo test --release -p ringpack-api --bin ringpack \
             openapi` and commit it"
        );
    }
}
