//! The map's jobs: Esc stops a map and keeps its rows, a stopped map goes on where it
//! stopped, a map the view cannot take falls back or is refused, and a map under way goes on
//! behind the main view.

use super::super::app::{App, View};
use super::super::jobs::{Lane, MapKey, Msg, Payload, Request};
use super::map::bounded;
use super::{app, focus_on, frame, press, settle, type_text};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// Opens the map on table1_b01 and hands it its first row, as the lane would; the map's key.
fn map_with_its_first_row() -> (App, MapKey) {
    let mut a = app("table1_b01");
    settle(&mut a);
    press(&mut a, KeyCode::Char('m'));
    let jobs = a.jobs();
    let job = jobs.iter().find(|j| j.lane == Lane::Map).unwrap();
    assert!(a.busy(Lane::Map));
    let key = a.map_key().unwrap();
    let method = backlash::methods::build(&key.method.0).unwrap();
    let row = backlash::map::row(&key.model, method.as_ref(), &key.spec, 0, &backlash::Control::new()).unwrap();
    a.on_message(Msg {
        lane: Lane::Map,
        ticket: job.ticket,
        payload: Payload::MapRow(row),
        elapsed: Default::default(),
    });
    (a, key)
}

/// The rows the map lane's new job asks for.
fn rows_asked(a: &mut App) -> Vec<usize> {
    let jobs = a.jobs();
    let job = jobs.iter().find(|j| j.lane == Lane::Map).unwrap();
    let Some(Request::ParameterMap(_, rows)) = &job.request else { panic!("{:?}", job.request) };
    rows.clone()
}

#[test]
fn esc_stops_the_map_and_keeps_its_rows() {
    let (mut a, key) = map_with_its_first_row();
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.view(), View::Map, "the first Esc stops");
    let stop = a.jobs();
    assert!(stop.iter().any(|j| j.lane == Lane::Map && j.request.is_none()), "a stop is sent");
    assert!(!a.busy(Lane::Map));
    assert_eq!(a.map_rows().map(<[_]>::len), Some(1), "the row so far stays");
    assert!(frame(&a, 120, 40).contains("stopped at"));
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.view(), View::Main, "the second goes back");
    press(&mut a, KeyCode::Char('m'));
    // m goes on where it stopped: the rows held are not asked again.
    let rows = rows_asked(&mut a);
    assert_eq!(rows.len(), key.spec.rows() - 1);
    assert!(!rows.contains(&0));
    assert_eq!(a.map_rows().map(<[_]>::len), Some(1));
}

/// A stopped map keeps its rows while another method's map runs, and shows them on coming
/// back.
#[test]
fn a_stopped_map_keeps_its_rows_across_a_method_change() {
    let (mut a, key) = map_with_its_first_row();
    press(&mut a, KeyCode::Esc);
    a.jobs();
    press(&mut a, KeyCode::Char('2'));
    assert!(a.jobs().iter().any(|j| j.lane == Lane::Map && j.request.is_some()), "the other method's map runs");
    assert_eq!(a.map_rows().map(<[_]>::len), Some(0));
    press(&mut a, KeyCode::Char('1'));
    assert_eq!(a.map_rows().map(<[_]>::len), Some(1), "the first map's row is kept");
    assert!(frame(&a, 120, 40).contains("stopped at 60/1800 cells"));
    // Going on asks only the rows it lacks.
    press(&mut a, KeyCode::Char('m'));
    press(&mut a, KeyCode::Char('m'));
    assert_eq!(rows_asked(&mut a).len(), key.spec.rows() - 1);
}

#[test]
fn a_map_the_view_cannot_take_falls_back_or_is_refused() {
    // The mesh order z is a whole number: 30 rows between 1 and 8 are not, so the mean force.
    let mut a = bounded("spur_mesh");
    settle(&mut a);
    focus_on(&mut a, "z");
    press(&mut a, KeyCode::Char('m'));
    let view = a.map_view().unwrap();
    assert_ne!(view.spec.y.key, "mesh_order");
    assert!(view.spec.validate(a.model()).is_ok());
    // Axes too big to draw are refused with the reason, the old map kept.
    let before = view.spec.clone();
    press(&mut a, KeyCode::Char('='));
    a.on_key(KeyEvent::new(KeyCode::Char('u'), KeyModifiers::CONTROL));
    type_text(&mut a, "omega=0.3:3:100000 mean_force=0:0.2:10");
    press(&mut a, KeyCode::Enter);
    let error = a.status().error.clone().unwrap_or_default();
    assert!(error.contains("at most 1000"), "{error}");
    assert_eq!(a.map_view().unwrap().spec, before);
}

#[test]
fn a_map_under_way_goes_on_behind_the_main_view() {
    let mut a = bounded("free_play");
    settle(&mut a);
    press(&mut a, KeyCode::Char('m'));
    let first = a.jobs();
    assert!(first.iter().any(|j| j.lane == Lane::Map && j.request.is_some()));
    press(&mut a, KeyCode::Char('m'));
    assert_eq!(a.view(), View::Main);
    assert!(a.jobs().iter().all(|j| j.lane != Lane::Map), "leaving the view neither stops nor restarts it");
    assert!(a.busy(Lane::Map));
    // Another model is another map: the old one stops, its rows kept for coming back.
    focus_on(&mut a, "C");
    press(&mut a, KeyCode::Right);
    assert!(a.jobs().iter().any(|j| j.lane == Lane::Map && j.request.is_none()), "stopped");
    // The main view's own w does not touch the map.
    press(&mut a, KeyCode::Left);
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Right);
    assert!(a.jobs().iter().any(|j| j.lane == Lane::Map && j.request.is_some()), "back to the first map's inputs");
    // Esc stops it from the main view too.
    press(&mut a, KeyCode::Esc);
    assert!(a.jobs().iter().any(|j| j.lane == Lane::Map && j.request.is_none()), "stopped by Esc");
    assert_eq!(a.view(), View::Main);
    assert!(a.status().message.as_deref().unwrap_or("").starts_with("map stopped"));
}
