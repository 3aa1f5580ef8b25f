//! `/v1/optimisations`: jobs ([`crate::jobs`]) submitted, listed, read,
//! cancelled, and their event streams (ended with a final `shutdown` event
//! when the service stops).

use crate::error::ApiError;
use crate::jobs::JobStatus;
use crate::server::Stopping;
use crate::service::{AppState, Owner, Wire};
use crate::store::{JobSummary, JobView};
use crate::wire::Optimisation;
use axum::body::{Body, Bytes};
use axum::extract::{FromRequestParts, Path, State};
use axum::http::request::Parts;
use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::{Json, Router};
use serde::Serialize;

/// The routes under `/v1`.
pub fn router() -> Router<AppState> {
    Router::new()
        .route("/optimisations", get(list).post(submit))
        .route("/optimisations/{id}", get(one).delete(cancel))
        .route("/optimisations/{id}/events", get(events))
}

/// A job's id and status (the answer to a submission or a cancellation).
#[derive(Serialize)]
struct JobState {
    id: String,
    status: JobStatus,
}

#[derive(Serialize)]
struct JobList {
    optimisations: Vec<JobSummary>,
}

async fn submit(
    State(st): State<AppState>,
    owner: Owner,
    Wire(req): Wire<Optimisation>,
) -> Result<Response, ApiError> {
    // Check the request (and evaluate its first design) before it is queued.
    let req = tokio::task::spawn_blocking(move || req.check().map(|()| req)).await??;
    let id = st.jobs.submit(&req, owner.key()).await?;
    let location = HeaderValue::try_from(format!("/v1/optimisations/{id}"))
        .map_err(|e| ApiError::Internal(format!("the job's location: {e}")))?;
    let body = JobState {
        id,
        status: JobStatus::Queued,
    };
    Ok((
        StatusCode::ACCEPTED,
        [(header::LOCATION, location)],
        Json(body),
    )
        .into_response())
}

async fn list(State(st): State<AppState>, owner: Owner) -> Result<Json<JobList>, ApiError> {
    Ok(Json(JobList {
        optimisations: st.jobs.store().list(owner.key()).await?,
    }))
}

async fn one(
    State(st): State<AppState>,
    owner: Owner,
    Path(id): Path<String>,
) -> Result<Json<JobView>, ApiError> {
    Ok(Json(st.jobs.get(&id, owner.key()).await?))
}

async fn cancel(
    State(st): State<AppState>,
    owner: Owner,
    Path(id): Path<String>,
) -> Result<Json<JobState>, ApiError> {
    st.jobs.cancel(&id, owner.key()).await?;
    Ok(Json(JobState {
        id,
        status: JobStatus::Cancelled,
    }))
}

/// The `Last-Event-ID` header: the sequence number of the last event seen (0
/// or more; 0 without the header).
struct LastEventId(i64);

impl<S: Send + Sync> FromRequestParts<S> for LastEventId {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, ApiError> {
        let Some(raw) = parts.headers.get("last-event-id") else {
            return Ok(LastEventId(0));
        };
        match raw.to_str().map(|t| t.trim().parse::<i64>()) {
            Ok(Ok(n)) if n >= 0 => Ok(LastEventId(n)),
            _ => {
                let shown = String::from_utf8_lossy(raw.as_bytes()).into_owned();
                Err(ApiError::InvalidHeader {
                    detail: format!("Last-Event-ID {shown:?} is not an event id"),
                    field: "Last-Event-ID",
                    value: shown,
                    allowed: "an integer, 0 or more",
                })
            }
        }
    }
}

async fn events(
    State(st): State<AppState>,
    owner: Owner,
    Path(id): Path<String>,
    LastEventId(last): LastEventId,
) -> Result<Response, ApiError> {
    // The request is checked before the job is looked up: a malformed
    // Last-Event-ID is a 400 whatever the job's state, then 404 or 410 before
    // the stream opens.
    st.jobs.get(&id, owner.key()).await?;
    let stream = st.jobs.clone().events(id, last).await?.into_response();
    Ok(until_stopping(stream, st.stopping.clone()))
}

/// The last event of a stream the service ends because it stops: the job is
/// not over (it resumes when the service starts again); reconnect with
/// `Last-Event-ID` then. It has no id, so the last id seen stays the last
/// event's.
pub const SHUTDOWN_EVENT: &str = "event: shutdown\ndata: {\"status\":\"stopping\",\"detail\":\"the service is stopping; the job resumes when it starts again: reconnect with Last-Event-ID\"}\nretry: 5000\n\n";

/// The event stream `resp`, ended with [`SHUTDOWN_EVENT`] when `stopping`
/// fires, so that shutdown waits for no stream. (axum's `Sse` writes each event
/// as one frame, so the stream is cut between events.)
fn until_stopping(resp: Response, stopping: Stopping) -> Response {
    use futures_util::StreamExt;
    let (parts, body) = resp.into_parts();
    let flag = stopping.clone();
    let live = body.into_data_stream().take_until(stopping.wait());
    let last = futures_util::stream::iter([()]).filter_map(move |()| {
        let stopped = flag.is_stopping();
        async move { stopped.then(|| Ok(Bytes::from_static(SHUTDOWN_EVENT.as_bytes()))) }
    });
    Response::from_parts(parts, Body::from_stream(live.chain(last)))
}
