//! Stored results for tests: what the lanes sent for a scenario's jobs, as JSON under
//! `src/tui/fixtures/`, replayed into an App (under the keys of its own jobs) so that
//! snapshots run no solver. `cargo test --profile ci write_fixtures -- --ignored` writes them
//! again.

mod mirror;

use super::jobs::{self, CurveResult, Job, Lane, Msg, Payload, Request};
use super::App;
use mirror::{
    compare_f, comparison, main_f, main_result, states, AttractorF, ColumnF, CompareF, MainF, MapRowF, ResponseF,
};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::time::Duration;

/// One message of a job, as stored.
#[derive(Serialize, Deserialize)]
enum PayloadF {
    Main(Box<MainF>),
    Compare(Vec<CompareF>),
    Response(ResponseF),
    Attractors(Vec<AttractorF>),
    Section(Vec<[f64; 2]>),
    Diagram(Vec<ColumnF>),
    Map(Vec<MapRowF>),
    /// The exact branch (its type reads back as it is).
    Branch(Box<Result<backlash::continuation::Branch, String>>),
    Failed(usize, String),
}

#[derive(Serialize, Deserialize)]
pub struct Fixture {
    messages: Vec<(PayloadF, f64)>,
}

impl Fixture {
    /// What the jobs sent, progress left out (a sweep as its whole response, a section or a
    /// diagram as one message).
    pub fn record(messages: &[Msg]) -> Fixture {
        let mut out = Vec::new();
        let (mut section, mut diagram, mut map) = (Vec::new(), Vec::new(), Vec::new());
        for m in messages {
            let ms = mirror::r(m.elapsed.as_secs_f64() * 1e3);
            match &m.payload {
                Payload::Main(_, main) => out.push((PayloadF::Main(Box::new(main_f(main))), ms)),
                Payload::Compare(_, rows) => out.push((PayloadF::Compare(rows.iter().map(compare_f).collect()), ms)),
                Payload::Response(key, r) => {
                    out.push((PayloadF::Response(ResponseF::of(key.method.name(), &r.response)), ms))
                }
                Payload::Attractors(_, list) => {
                    out.push((PayloadF::Attractors(list.iter().map(AttractorF::of).collect()), ms))
                }
                Payload::SectionPoints(points) => section.extend(states(points)),
                Payload::DiagramColumn(c) => diagram.push(ColumnF::of(c)),
                Payload::MapRow(row) => map.push(MapRowF::of(row)),
                Payload::Done if m.lane == Lane::Map && !section.is_empty() => {
                    out.push((PayloadF::Section(std::mem::take(&mut section)), ms))
                }
                Payload::Done if m.lane == Lane::Map && !map.is_empty() => {
                    out.push((PayloadF::Map(std::mem::take(&mut map)), ms))
                }
                Payload::Done if m.lane == Lane::Map => out.push((PayloadF::Diagram(std::mem::take(&mut diagram)), ms)),
                Payload::Failed(e) => out.push((PayloadF::Failed(m.lane.index(), e.clone()), ms)),
                Payload::Branch(_, found) => out.push((PayloadF::Branch(found.clone()), ms)),
                Payload::BranchRow(_)
                | Payload::SweepPoint(_)
                | Payload::Progress(..)
                | Payload::Done
                | Payload::Thresholds(..)
                // A train's view computes its own in its tests.
                | Payload::TrainMain(..)
                | Payload::TrainSweep(..)
                | Payload::TrainSweepRow(_)
                | Payload::TrainBranch(..)
                | Payload::TrainBranchRow(_)
                | Payload::TrainCompare(..)
                | Payload::TrainColumn(_)
                | Payload::TrainSectionPoints(_)
                | Payload::TrainAttractors(..)
                | Payload::TrainMapRow(_)
                | Payload::TrainThresholds(..) => {}
            }
        }
        Fixture { messages: out }
    }

    /// The stored messages for `app`'s current jobs, as the lanes would send them.
    pub fn replay(self, app: &mut App) {
        let jobs = app.jobs();
        let job = |lane: Lane| jobs.iter().find(|j| j.lane == lane && j.request.is_some());
        for (payload, ms) in self.messages {
            let elapsed = Duration::from_secs_f64(ms / 1e3);
            let lane = match &payload {
                PayloadF::Main(_) | PayloadF::Compare(_) => Lane::Point,
                PayloadF::Response(_) | PayloadF::Branch(_) => Lane::Curve,
                PayloadF::Attractors(_) => Lane::Attractors,
                PayloadF::Section(_) | PayloadF::Diagram(_) | PayloadF::Map(_) => Lane::Map,
                PayloadF::Failed(lane, _) => Lane::ALL[*lane],
            };
            // A result the app holds already has no job: nothing to replay.
            let Some(Job { ticket, request: Some(request), .. }) = job(lane) else { continue };
            let mut send = |payload| app.on_message(Msg { lane, ticket: *ticket, payload, elapsed });
            match (payload, request) {
                (PayloadF::Main(m), Request::Main(key)) => {
                    send(Payload::Main(key.clone(), Box::new(main_result(*m))));
                }
                (PayloadF::Compare(rows), Request::Compare(key)) => {
                    send(Payload::Compare(key.clone(), rows.into_iter().map(comparison).collect()));
                }
                (PayloadF::Response(r), Request::Response(key)) => {
                    send(Payload::Response(key.clone(), Box::new(CurveResult { response: r.response() })));
                }
                (PayloadF::Response(r), Request::Responses(keys)) => {
                    if let Some(key) = keys.iter().find(|k| k.method.name() == r.method) {
                        send(Payload::Response(key.clone(), Box::new(CurveResult { response: r.response() })));
                    }
                }
                (PayloadF::Attractors(list), Request::Attractors(key)) => {
                    send(Payload::Attractors(key.clone(), list.into_iter().map(AttractorF::attractor).collect()));
                }
                (PayloadF::Section(points), Request::Section(_)) => {
                    send(Payload::SectionPoints(points));
                    send(Payload::Done);
                }
                (PayloadF::Diagram(columns), Request::Diagram(_)) => {
                    for c in columns {
                        send(Payload::DiagramColumn(c.column()));
                    }
                    send(Payload::Done);
                }
                (PayloadF::Map(rows), Request::ParameterMap(..)) => {
                    for row in rows {
                        send(Payload::MapRow(row.row()));
                    }
                    send(Payload::Done);
                }
                (PayloadF::Branch(found), Request::Branch(key)) => {
                    send(Payload::Branch(key.clone(), found));
                }
                (PayloadF::Failed(_, e), _) => {
                    send(Payload::Failed(e));
                }
                _ => {}
            }
        }
    }

    fn path(name: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/tui/fixtures").join(format!("{name}.json"))
    }

    pub fn load(name: &str) -> Fixture {
        let path = Fixture::path(name);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    }

    pub fn save(&self, name: &str) {
        let path = Fixture::path(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, serde_json::to_string(self).unwrap() + "\n").unwrap();
    }

    /// Runs `app`'s jobs with the solvers (for writing fixtures) and records what they sent.
    pub fn compute(app: &mut App) -> Fixture {
        let messages = std::sync::Mutex::new(Vec::new());
        for job in app.jobs() {
            jobs::run(&job, &backlash::Control::new(), &|m| messages.lock().unwrap().push(m));
        }
        Fixture::record(&messages.into_inner().unwrap())
    }
}
