//! The y scales set with `y` (issue 29): every view lists the charts it draws, keys zoom,
//! pan, type bounds and take a log scale, refusals keep the typing, and `0` gives the
//! chart's own scale back.

use super::super::app::{Popup, View};
use super::super::layout::{PlotFrame, Screen};
use super::views::computed;
use super::{draw, frame, press, type_text};
use ratatui::crossterm::event::KeyCode;
use std::collections::BTreeSet;

fn drawn<'a>(screen: &'a Screen, name: &str) -> &'a PlotFrame {
    screen.plots.iter().find(|p| p.name == name).unwrap_or_else(|| panic!("{name} is not drawn"))
}

fn close(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
}

/// The popup lists the charts by name: every chart a view draws is there, and nothing else.
#[test]
fn every_view_lists_the_charts_it_draws() {
    for (name, view) in [
        ("b01-exact", View::Main),
        ("b01-branch", View::Main),
        ("b01-compare-0.7", View::Compare),
        ("free_play-poincare", View::Poincare),
        ("b01-bifurcation", View::Bifurcation),
        ("clutch-gear", View::Gear),
        ("free_play-map", View::Map),
    ] {
        let mut a = computed(name);
        if a.popup().is_some() {
            press(&mut a, KeyCode::Esc);
        }
        assert_eq!(a.view(), view, "{name}");
        let (_, screen) = draw(&a, 120, 40);
        let shown: BTreeSet<&str> = screen.plots.iter().map(|p| p.name).collect();
        let listed: BTreeSet<&str> = a.charts().iter().map(|c| c.name).collect();
        // The map's y axis is a parameter, typed with `=`: it lists none.
        let expected = if view == View::Map { BTreeSet::new() } else { shown };
        assert_eq!(listed, expected, "{name}");
    }
}

#[test]
fn keys_type_zoom_pan_and_log_a_charts_scale_and_zero_gives_it_back() {
    let mut a = computed("b01-exact");
    let (_, screen) = draw(&a, 120, 40);
    let own = drawn(&screen, "frequency").y;
    press(&mut a, KeyCode::Char('y'));
    assert!(matches!(a.popup(), Some(Popup::Scales { selected: 0 })));
    // The third chart of the main view is the frequency response.
    press(&mut a, KeyCode::Down);
    press(&mut a, KeyCode::Down);
    assert!(matches!(a.popup(), Some(Popup::Scales { selected: 2 })));
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "0.2 0.9");
    press(&mut a, KeyCode::Enter);
    assert!(matches!(a.popup(), Some(Popup::Scales { selected: 2 })));
    let y = |a: &super::super::app::App| drawn(&draw(a, 120, 40).1, "frequency").y;
    assert!(close(y(&a), [0.2, 0.9]), "{:?}", y(&a));
    // Zoom in halves the span about its middle; a pan moves a quarter of it.
    press(&mut a, KeyCode::Char('+'));
    assert!(close(y(&a), [0.375, 0.725]), "{:?}", y(&a));
    press(&mut a, KeyCode::PageUp);
    assert!(close(y(&a), [0.4625, 0.8125]), "{:?}", y(&a));
    press(&mut a, KeyCode::PageDown);
    press(&mut a, KeyCode::Char('-'));
    assert!(close(y(&a), [0.2, 0.9]), "{:?}", y(&a));
    // The points the typed bounds cut off are counted on the border.
    assert!(frame(&a, 120, 40).contains("points off scale"));
    // A log scale of the typed bounds: their decades.
    press(&mut a, KeyCode::Char('l'));
    let (_, screen) = draw(&a, 120, 40);
    let log = drawn(&screen, "frequency");
    assert!(log.y_decades && close(log.y, [0.2f64.log10(), 0.9f64.log10()]), "{:?}", log.y);
    // Bounds out of order are refused and the typing is kept; Esc goes back to the list.
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "1 0.5");
    press(&mut a, KeyCode::Enter);
    assert!(matches!(a.popup(), Some(Popup::ScaleBounds { text, .. }) if text == "1 0.5"));
    assert!(a.status().message.as_deref().is_some_and(|m| m.contains("lower bound")), "{:?}", a.status());
    // Zero is no bound of a log scale.
    type_text(&mut a, "0 1");
    press(&mut a, KeyCode::Enter);
    assert!(matches!(a.popup(), Some(Popup::ScaleBounds { .. })));
    assert!(a.status().message.as_deref().is_some_and(|m| m.contains("above zero")));
    press(&mut a, KeyCode::Esc);
    assert!(matches!(a.popup(), Some(Popup::Scales { selected: 2 })));
    // A chart of signed values takes no log scale, and says why.
    press(&mut a, KeyCode::Up);
    press(&mut a, KeyCode::Up);
    press(&mut a, KeyCode::Char('l'));
    assert!(a.status().message.as_deref().is_some_and(|m| m.contains("signed")), "{:?}", a.status());
    // The scales stay when the popup closes, and go with `0`.
    press(&mut a, KeyCode::Esc);
    assert!(a.popup().is_none() && drawn(&draw(&a, 120, 40).1, "frequency").y_decades);
    press(&mut a, KeyCode::Char('y'));
    for _ in 0..2 {
        press(&mut a, KeyCode::Down);
    }
    press(&mut a, KeyCode::Char('0'));
    let back = drawn(&draw(&a, 120, 40).1, "frequency").y;
    assert!(close(back, own), "{back:?} {own:?}");
    assert!(!a.y_scales().is_set("frequency"));
}

/// The map view has no y scale to set (its axes are typed); a reset forgets the scales.
#[test]
fn the_map_has_no_scales_and_a_reset_forgets_them() {
    let mut a = computed("free_play-map");
    press(&mut a, KeyCode::Char('y'));
    assert!(a.popup().is_none());
    let mut a = computed("b01-exact");
    press(&mut a, KeyCode::Char('y'));
    press(&mut a, KeyCode::Char('+'));
    assert!(a.y_scales().is_set("time"));
    press(&mut a, KeyCode::Esc);
    press(&mut a, KeyCode::Char('r'));
    press(&mut a, KeyCode::Char('y'));
    assert!(!a.y_scales().is_set("time"));
}

/// The strip over the charts, with the selected chart's scale typed and in log.
#[test]
fn scale_strip_snapshots() {
    let mut a = computed("b01-exact");
    press(&mut a, KeyCode::Char('y'));
    press(&mut a, KeyCode::Down);
    press(&mut a, KeyCode::Down);
    press(&mut a, KeyCode::Char('l'));
    for (w, h) in [(80, 24), (120, 40)] {
        insta::assert_snapshot!(format!("scales_frequency_log_{w}x{h}"), frame(&a, w, h));
    }
    press(&mut a, KeyCode::Up);
    press(&mut a, KeyCode::Up);
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "-0.5 0.5");
    for (w, h) in [(80, 24), (120, 40)] {
        insta::assert_snapshot!(format!("scales_typing_{w}x{h}"), frame(&a, w, h));
    }
}
