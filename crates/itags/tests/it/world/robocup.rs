//! The RoboCup Rescue importer: the shipped test map checked against a
//! plain text scan of the same file, hand-made maps with known answers,
//! every error class, and a synthetic city of a few MB.

use crate::common;

use std::collections::HashMap;
use std::fmt::Write as _;

use itags::geometry::{Point, check_ring, ring_boundary_distance, ring_contains};
use itags::world::robocup::{self, RobocupError, RobocupMap};

/// Ids of the elements opened by `tag` (`<rcr:road `, ...), in file order.
fn scan_ids(text: &str, tag: &str) -> Vec<String> {
    text.match_indices(tag)
        .map(|(i, _)| {
            let rest = &text[i..];
            let start = rest.find("gml:id=\"").unwrap() + "gml:id=\"".len();
            let len = rest[start..].find('"').unwrap();
            rest[start..start + len].to_string()
        })
        .collect()
}

/// The bounding box of every `<gml:coordinates>` in the text.
fn scan_bounds(text: &str) -> (Point, Point) {
    let (mut min, mut max) = (
        Point::new(f64::INFINITY, f64::INFINITY),
        Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for piece in text.split("<gml:coordinates>").skip(1) {
        let body = &piece[..piece.find("</gml:coordinates>").unwrap()];
        let (x, y) = body.split_once(',').unwrap();
        let (x, y): (f64, f64) = (x.trim().parse().unwrap(), y.trim().parse().unwrap());
        min = Point::new(min.x.min(x), min.y.min(y));
        max = Point::new(max.x.max(x), max.y.max(y));
    }
    (min, max)
}

fn assert_place_on_road(map: &RobocupMap, name: &str, p: Point) {
    assert!(
        map.roads.iter().any(|r| ring_contains(&r.polygon, p)),
        "{name} at {p} is on no road"
    );
    if let Some(b) = map.buildings.iter().find(|b| ring_contains(&b.polygon, p)) {
        panic!("{name} at {p} is inside building {}", b.id);
    }
}

#[test]
fn test_map_loads_and_matches_a_text_scan() {
    let path = common::robocup_test_map();
    let text = std::fs::read_to_string(&path).unwrap();
    let map = robocup::load(&path, 1.0).unwrap();

    assert_eq!(text.matches("<rcr:road ").count(), 58);
    assert_eq!(text.matches("<rcr:building ").count(), 37);
    assert_eq!(map.roads.len(), text.matches("<rcr:road ").count());
    assert_eq!(map.buildings.len(), text.matches("<rcr:building ").count());
    let road_ids: Vec<String> = map.roads.iter().map(|a| a.id.clone()).collect();
    let building_ids: Vec<String> = map.buildings.iter().map(|a| a.id.clone()).collect();
    assert_eq!(road_ids, scan_ids(&text, "<rcr:road "));
    assert_eq!(building_ids, scan_ids(&text, "<rcr:building "));

    let (min, max) = scan_bounds(&text);
    assert_eq!(map.bounds.min, min);
    assert_eq!(map.bounds.max, max);

    for area in map.roads.iter().chain(&map.buildings) {
        assert_eq!(check_ring(&area.polygon), Ok(()), "area {}", area.id);
        for p in &area.polygon {
            assert!(map.bounds.contains_disc(*p, 0.0), "area {}", area.id);
        }
    }

    let names: Vec<&str> = map.places.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "refuge-0",
            "refuge-1",
            "civilian-0",
            "civilian-1",
            "civilian-2",
            "civilian-3",
            "civilian-4",
            "firebrigade-0",
            "policeforce-0",
            "ambulanceteam-0",
        ]
    );
    for (name, p) in &map.places {
        assert_place_on_road(&map, name, *p);
    }
    // Five civilians in one building share one point.
    assert!(map.places[2..7].iter().all(|(_, p)| *p == map.places[2].1));

    assert_eq!(robocup::load(&path, 1.0).unwrap(), map, "not deterministic");
}

#[test]
fn test_map_without_scenario_has_no_places() {
    let path = common::robocup_test_map();
    let text = std::fs::read_to_string(&path).unwrap();
    let map = robocup::parse(&text, None, 1.0).unwrap();
    assert!(map.places.is_empty());
    assert_eq!(map.roads.len(), 58);
}

/// Two roads and a building (y up):
///
/// ```text
///  (0,10) n8 +-----+ n7 (6,10)
///            | 200 |
///  (0,4)  n4 +-----+ n3 (6,4) ------+ n2 (10,4) ------+ n6 (20,4)
///            |     road 100         |    road 101     |
///            |                      |                 |
///  (0,-2) n0 +                      + n1 (10,0) ------+ n5 (20,0)
/// ```
///
/// Road 100's bottom runs from n0 (0,-2) to n1 (10,0). Building 200's
/// entrance is edge 13 (n3-n4, shared with road 100); road 101 walks edge 11
/// backwards.
const TINY: &str = r##"<?xml version="1.0" encoding="UTF-8"?>
<rcr:map xmlns:rcr="urn:roborescue:map:gml" xmlns:xlink="http://www.w3.org/1999/xlink" xmlns:gml="http://www.opengis.net/gml">
  <rcr:nodelist>
    <gml:Node gml:id="0"><gml:pointProperty><gml:Point><gml:coordinates>0,-2</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="1"><gml:pointProperty><gml:Point><gml:coordinates>10,0</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="2"><gml:pointProperty><gml:Point><gml:coordinates>10,4</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="3"><gml:pointProperty><gml:Point><gml:coordinates>6,4</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="4"><gml:pointProperty><gml:Point><gml:coordinates>0,4</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="5"><gml:pointProperty><gml:Point><gml:coordinates>20,0</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="6"><gml:pointProperty><gml:Point><gml:coordinates>20,4</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="7"><gml:pointProperty><gml:Point><gml:coordinates>6,10</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="8"><gml:pointProperty><gml:Point><gml:coordinates>0,10</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
  </rcr:nodelist>
  <rcr:edgelist>
    <gml:Edge gml:id="10"><gml:directedNode orientation="-" xlink:href="#0"/><gml:directedNode orientation="+" xlink:href="#1"/></gml:Edge>
    <gml:Edge gml:id="11"><gml:directedNode orientation="-" xlink:href="#1"/><gml:directedNode orientation="+" xlink:href="#2"/></gml:Edge>
    <gml:Edge gml:id="12"><gml:directedNode orientation="-" xlink:href="#2"/><gml:directedNode orientation="+" xlink:href="#3"/></gml:Edge>
    <gml:Edge gml:id="13"><gml:directedNode orientation="-" xlink:href="#3"/><gml:directedNode orientation="+" xlink:href="#4"/></gml:Edge>
    <gml:Edge gml:id="14"><gml:directedNode orientation="-" xlink:href="#4"/><gml:directedNode orientation="+" xlink:href="#0"/></gml:Edge>
    <gml:Edge gml:id="15"><gml:directedNode orientation="-" xlink:href="#1"/><gml:directedNode orientation="+" xlink:href="#5"/></gml:Edge>
    <gml:Edge gml:id="16"><gml:directedNode orientation="-" xlink:href="#5"/><gml:directedNode orientation="+" xlink:href="#6"/></gml:Edge>
    <gml:Edge gml:id="17"><gml:directedNode orientation="-" xlink:href="#6"/><gml:directedNode orientation="+" xlink:href="#2"/></gml:Edge>
    <gml:Edge gml:id="18"><gml:directedNode orientation="-" xlink:href="#3"/><gml:directedNode orientation="+" xlink:href="#7"/></gml:Edge>
    <gml:Edge gml:id="19"><gml:directedNode orientation="-" xlink:href="#7"/><gml:directedNode orientation="+" xlink:href="#8"/></gml:Edge>
    <gml:Edge gml:id="20"><gml:directedNode orientation="-" xlink:href="#8"/><gml:directedNode orientation="+" xlink:href="#4"/></gml:Edge>
  </rcr:edgelist>
  <rcr:buildinglist>
    <rcr:building gml:id="200">
      <gml:Face rcr:floors="1">
        <gml:directedEdge orientation="-" xlink:href="#13" rcr:neighbour="100"/>
        <gml:directedEdge orientation="+" xlink:href="#18"/>
        <gml:directedEdge orientation="+" xlink:href="#19"/>
        <gml:directedEdge orientation="+" xlink:href="#20"/>
      </gml:Face>
    </rcr:building>
  </rcr:buildinglist>
  <rcr:roadlist>
    <rcr:road gml:id="100">
      <gml:Face>
        <gml:directedEdge orientation="+" xlink:href="#10"/>
        <gml:directedEdge orientation="+" xlink:href="#11" rcr:neighbour="101"/>
        <gml:directedEdge orientation="+" xlink:href="#12"/>
        <gml:directedEdge orientation="+" xlink:href="#13" rcr:neighbour="200"/>
        <gml:directedEdge orientation="+" xlink:href="#14"/>
      </gml:Face>
    </rcr:road>
    <rcr:road gml:id="101">
      <gml:Face>
        <gml:directedEdge orientation="+" xlink:href="#15"/>
        <gml:directedEdge orientation="+" xlink:href="#16"/>
        <gml:directedEdge orientation="+" xlink:href="#17"/>
        <gml:directedEdge orientation="-" xlink:href="#11" rcr:neighbour="100"/>
      </gml:Face>
    </rcr:road>
  </rcr:roadlist>
</rcr:map>
"##;

const TINY_SCENARIO: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<scenario:scenario xmlns:scenario="urn:roborescue:map:scenario">
  <scenario:refuge scenario:location="200" scenario:bedCapacity="2"/>
  <scenario:civilian scenario:location="101"/>
  <scenario:civilian scenario:location="100"/>
  <scenario:civilian scenario:location="200"/>
  <scenario:refuge scenario:location="101"/>
</scenario:scenario>
"#;

fn points(coords: &[[f64; 2]]) -> Vec<Point> {
    coords.iter().map(|&p| p.into()).collect()
}

fn assert_near(p: Point, q: Point) {
    assert!(p.distance(q) < 1e-9, "{p} is not {q}");
}

#[test]
fn tiny_map_polygons_bounds_and_places() {
    let map = robocup::parse(TINY, Some(TINY_SCENARIO), 1.0).unwrap();
    assert_eq!(map.bounds.min, Point::new(0.0, -2.0));
    assert_eq!(map.bounds.max, Point::new(20.0, 10.0));
    assert_eq!(map.roads.len(), 2);
    assert_eq!(map.roads[0].id, "100");
    assert_eq!(
        map.roads[0].polygon,
        points(&[[0., -2.], [10., 0.], [10., 4.], [6., 4.], [0., 4.]])
    );
    assert_eq!(map.roads[1].id, "101");
    // The last side walks edge 11 (n1 -> n2) backwards: from n2 to n1.
    assert_eq!(
        map.roads[1].polygon,
        points(&[[10., 0.], [20., 0.], [20., 4.], [10., 4.]])
    );
    assert_eq!(map.buildings.len(), 1);
    assert_eq!(map.buildings[0].id, "200");
    assert_eq!(
        map.buildings[0].polygon,
        points(&[[0., 4.], [6., 4.], [6., 10.], [0., 10.]])
    );

    let names: Vec<&str> = map.places.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "refuge-0",
            "civilian-0",
            "civilian-1",
            "civilian-2",
            "refuge-1"
        ]
    );
    // Building 200's entrance (0,4)-(6,4) has its midpoint at (3,4); the ray
    // down meets road 100's bottom (0,-2)-(10,0) at y = -2 + 3/5 = -1.4, so
    // the chord runs from y = 4 to y = -1.4 and its midpoint is (3, 1.3).
    assert_near(map.places[0].1, Point::new(3.0, 1.3));
    assert_near(map.places[3].1, Point::new(3.0, 1.3));
    // Road 101 is a 10 x 4 rectangle: its centroid (15,2) is 2 from the edge.
    assert_near(map.places[1].1, Point::new(15.0, 2.0));
    assert_near(map.places[4].1, Point::new(15.0, 2.0));
    // Road 100 is a trapezoid of area 50 with heights 6 (x = 0) and 4
    // (x = 10): its centroid is (14/3, 22/15).
    assert_near(map.places[2].1, Point::new(14.0 / 3.0, 22.0 / 15.0));
    for (name, p) in &map.places {
        assert_place_on_road(&map, name, *p);
    }
}

#[test]
fn scale_multiplies_every_coordinate() {
    let full = robocup::parse(TINY, Some(TINY_SCENARIO), 1.0).unwrap();
    let half = robocup::parse(TINY, Some(TINY_SCENARIO), 0.5).unwrap();
    let halve = |p: Point| Point::new(p.x * 0.5, p.y * 0.5);
    assert_eq!(half.bounds.min, halve(full.bounds.min));
    assert_eq!(half.bounds.max, halve(full.bounds.max));
    for (h, f) in half
        .roads
        .iter()
        .chain(&half.buildings)
        .zip(full.roads.iter().chain(&full.buildings))
    {
        assert_eq!(h.id, f.id);
        let expected: Vec<Point> = f.polygon.iter().map(|&p| halve(p)).collect();
        assert_eq!(h.polygon, expected);
    }
    assert_near(half.places[0].1, Point::new(1.5, 0.65));
    for (name, p) in &half.places {
        assert_place_on_road(&half, name, *p);
    }
    assert!(matches!(
        robocup::parse(TINY, None, 0.0),
        Err(RobocupError::Scale { .. })
    ));
    assert!(matches!(
        robocup::parse(TINY, None, f64::NAN),
        Err(RobocupError::Scale { .. })
    ));
}

/// A narrow L-shaped road (1 wide) whose centroid lies outside it, and a
/// building south of its foot facing it with a clockwise ring.
const NARROW: &str = r##"<rcr:map xmlns:rcr="urn:roborescue:map:gml" xmlns:xlink="http://www.w3.org/1999/xlink" xmlns:gml="http://www.opengis.net/gml">
  <rcr:nodelist>
    <gml:Node gml:id="1"><gml:pointProperty><gml:Point><gml:coordinates>0,0</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="2"><gml:pointProperty><gml:Point><gml:coordinates>10,0</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="3"><gml:pointProperty><gml:Point><gml:coordinates>10,1</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="4"><gml:pointProperty><gml:Point><gml:coordinates>1,1</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="5"><gml:pointProperty><gml:Point><gml:coordinates>1,10</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="6"><gml:pointProperty><gml:Point><gml:coordinates>0,10</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="7"><gml:pointProperty><gml:Point><gml:coordinates>4,-3</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="8"><gml:pointProperty><gml:Point><gml:coordinates>8,-3</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="9"><gml:pointProperty><gml:Point><gml:coordinates>8,0</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
    <gml:Node gml:id="10"><gml:pointProperty><gml:Point><gml:coordinates>4,0</gml:coordinates></gml:Point></gml:pointProperty></gml:Node>
  </rcr:nodelist>
  <rcr:edgelist>
    <gml:Edge gml:id="a"><gml:directedNode xlink:href="#1"/><gml:directedNode xlink:href="#10"/></gml:Edge>
    <gml:Edge gml:id="b"><gml:directedNode xlink:href="#10"/><gml:directedNode xlink:href="#9"/></gml:Edge>
    <gml:Edge gml:id="c"><gml:directedNode xlink:href="#9"/><gml:directedNode xlink:href="#2"/></gml:Edge>
    <gml:Edge gml:id="d"><gml:directedNode xlink:href="#2"/><gml:directedNode xlink:href="#3"/></gml:Edge>
    <gml:Edge gml:id="e"><gml:directedNode xlink:href="#3"/><gml:directedNode xlink:href="#4"/></gml:Edge>
    <gml:Edge gml:id="f"><gml:directedNode xlink:href="#4"/><gml:directedNode xlink:href="#5"/></gml:Edge>
    <gml:Edge gml:id="g"><gml:directedNode xlink:href="#5"/><gml:directedNode xlink:href="#6"/></gml:Edge>
    <gml:Edge gml:id="h"><gml:directedNode xlink:href="#6"/><gml:directedNode xlink:href="#1"/></gml:Edge>
    <gml:Edge gml:id="i"><gml:directedNode xlink:href="#10"/><gml:directedNode xlink:href="#7"/></gml:Edge>
    <gml:Edge gml:id="j"><gml:directedNode xlink:href="#7"/><gml:directedNode xlink:href="#8"/></gml:Edge>
    <gml:Edge gml:id="k"><gml:directedNode xlink:href="#8"/><gml:directedNode xlink:href="#9"/></gml:Edge>
  </rcr:edgelist>
  <rcr:buildinglist>
    <rcr:building gml:id="B">
      <gml:Face>
        <gml:directedEdge orientation="+" xlink:href="#b" rcr:neighbour="R"/>
        <gml:directedEdge orientation="-" xlink:href="#k"/>
        <gml:directedEdge orientation="-" xlink:href="#j"/>
        <gml:directedEdge orientation="-" xlink:href="#i"/>
      </gml:Face>
    </rcr:building>
  </rcr:buildinglist>
  <rcr:roadlist>
    <rcr:road gml:id="R">
      <gml:Face>
        <gml:directedEdge xlink:href="#a"/><gml:directedEdge xlink:href="#b"/><gml:directedEdge xlink:href="#c"/>
        <gml:directedEdge xlink:href="#d"/><gml:directedEdge xlink:href="#e"/><gml:directedEdge xlink:href="#f"/>
        <gml:directedEdge xlink:href="#g"/><gml:directedEdge xlink:href="#h"/>
      </gml:Face>
    </rcr:road>
  </rcr:roadlist>
</rcr:map>
"##;

#[test]
fn narrow_road_place_and_clockwise_building() {
    let scenario = r#"<scenario:scenario xmlns:scenario="urn:roborescue:map:scenario">
      <scenario:policeforce scenario:location="R"/>
      <scenario:hydrant scenario:location="B"/>
    </scenario:scenario>"#;
    let map = robocup::parse(NARROW, Some(scenario), 1.0).unwrap();
    let road = &map.roads[0].polygon;
    assert_eq!(
        *road,
        points(&[
            [0., 0.],
            [4., 0.],
            [8., 0.],
            [10., 0.],
            [10., 1.],
            [1., 1.],
            [1., 10.],
            [0., 10.]
        ])
    );
    assert!(!ring_contains(road, Point::new(2.8, 2.8)));
    let (name, p) = &map.places[0];
    assert_eq!(name, "policeforce-0");
    assert!(ring_contains(road, *p), "{p}");
    // Nowhere in a road 1 wide is farther than 0.5 from its boundary.
    assert!((ring_boundary_distance(road, *p) - 0.5).abs() < 1e-9, "{p}");
    // The building (4,0)-(8,0)-(8,-3)-(4,-3) is clockwise; its entrance
    // (4,0)-(8,0) faces up into the road's foot, whose chord from (6,0) to
    // (6,1) has its midpoint at (6, 0.5).
    assert_eq!(map.places[1].0, "hydrant-0");
    assert_near(map.places[1].1, Point::new(6.0, 0.5));
}

fn format_error(result: Result<RobocupMap, RobocupError>) -> (String, u32, String) {
    match result {
        Err(RobocupError::Format {
            file,
            line,
            message,
        }) => (file, line, message),
        other => panic!("expected a format error, got {other:?}"),
    }
}

/// The 1-based line of the first line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> u32 {
    text.lines().position(|l| l.contains(needle)).unwrap() as u32 + 1
}

#[test]
fn unknown_edge_reference_is_named() {
    let gml = TINY.replace(
        r##"orientation="+" xlink:href="#19"/>"##,
        r##"orientation="+" xlink:href="#99"/>"##,
    );
    let (file, line, message) = format_error(robocup::parse(&gml, None, 1.0));
    assert_eq!(file, robocup::GML_LABEL);
    assert_eq!(line, line_of(&gml, "#99"));
    assert!(message.contains("building 200"), "{message}");
    assert!(message.contains("unknown edge 99"), "{message}");
}

#[test]
fn unknown_node_reference_is_named() {
    let gml = TINY.replace(
        r##"xlink:href="#8"/></gml:Edge>"##,
        r##"xlink:href="#88"/></gml:Edge>"##,
    );
    let (_, line, message) = format_error(robocup::parse(&gml, None, 1.0));
    assert_eq!(line, line_of(&gml, "#88"));
    assert!(
        message.contains("edge 19") && message.contains("unknown node 88"),
        "{message}"
    );
}

#[test]
fn edges_that_do_not_connect_are_named() {
    let gml = TINY.replace(
        r##"<gml:directedEdge orientation="+" xlink:href="#18"/>
        <gml:directedEdge orientation="+" xlink:href="#19"/>"##,
        r##"<gml:directedEdge orientation="+" xlink:href="#19"/>
        <gml:directedEdge orientation="+" xlink:href="#18"/>"##,
    );
    let (_, line, message) = format_error(robocup::parse(&gml, None, 1.0));
    assert_eq!(line, line_of(&gml, "#19"));
    assert!(message.contains("building 200"), "{message}");
    assert!(
        message.contains("edge 13 ends at node 3") && message.contains("edge 19 starts at node 7"),
        "{message}"
    );
    // A face whose last edge does not come back to the start.
    let gml = TINY.replace(
        r##"        <gml:directedEdge orientation="-" xlink:href="#11" rcr:neighbour="100"/>
"##,
        "",
    );
    let (_, _, message) = format_error(robocup::parse(&gml, None, 1.0));
    assert!(
        message.contains("road 101") && message.contains("does not close"),
        "{message}"
    );
}

#[test]
fn bad_coordinates_are_named() {
    for bad in ["6,abc", "6", "6,4,1", "NaN,4", ""] {
        let gml = TINY.replace(
            "<gml:coordinates>6,4</gml:coordinates>",
            &format!("<gml:coordinates>{bad}</gml:coordinates>"),
        );
        let (_, line, message) = format_error(robocup::parse(&gml, None, 1.0));
        assert_eq!(line, line_of(&gml, r#"gml:id="3""#), "{bad}");
        assert!(message.contains("node 3"), "{message}");
        assert!(message.contains("coordinates"), "{message}");
    }
}

#[test]
fn missing_id_is_reported_with_its_line() {
    let gml = TINY.replace(r#"<rcr:road gml:id="101">"#, "<rcr:road>");
    let (_, line, message) = format_error(robocup::parse(&gml, None, 1.0));
    assert_eq!(line, line_of(&gml, "<rcr:road>"));
    assert!(message.contains("without a gml:id"), "{message}");
}

#[test]
fn self_intersecting_face_is_rejected_not_dropped() {
    // Building 200 as a bow tie: (0,4) -> (6,10) -> (6,4) -> (0,10); its
    // sides (0,4)-(6,10) and (6,4)-(0,10) cross.
    let start = TINY.find("    <rcr:building ").unwrap();
    let end = TINY.find("  </rcr:buildinglist>").unwrap();
    let gml = format!(
        "{}{}{}",
        &TINY[..start],
        r##"    <rcr:building gml:id="200">
      <gml:Face>
        <gml:directedEdge xlink:href="#21"/>
        <gml:directedEdge xlink:href="#22"/>
        <gml:directedEdge xlink:href="#23"/>
        <gml:directedEdge xlink:href="#24"/>
      </gml:Face>
    </rcr:building>
"##,
        &TINY[end..]
    )
    .replace(
        "  </rcr:edgelist>",
        r##"    <gml:Edge gml:id="21"><gml:directedNode xlink:href="#4"/><gml:directedNode xlink:href="#7"/></gml:Edge>
    <gml:Edge gml:id="22"><gml:directedNode xlink:href="#7"/><gml:directedNode xlink:href="#3"/></gml:Edge>
    <gml:Edge gml:id="23"><gml:directedNode xlink:href="#3"/><gml:directedNode xlink:href="#8"/></gml:Edge>
    <gml:Edge gml:id="24"><gml:directedNode xlink:href="#8"/><gml:directedNode xlink:href="#4"/></gml:Edge>
  </rcr:edgelist>"##,
    );
    let (_, line, message) = format_error(robocup::parse(&gml, None, 1.0));
    assert_eq!(line, line_of(&gml, r#"<rcr:building gml:id="200">"#));
    assert!(message.contains("building 200"), "{message}");
    assert!(message.contains("cross or overlap"), "{message}");
}

#[test]
fn unknown_scenario_location_is_named() {
    let scenario = TINY_SCENARIO.replace(r#"location="101""#, r#"location="999""#);
    let (file, line, message) = format_error(robocup::parse(TINY, Some(&scenario), 1.0));
    assert_eq!(file, robocup::SCENARIO_LABEL);
    assert_eq!(line, line_of(&scenario, "999"));
    assert!(message.contains("civilian-0"), "{message}");
    assert!(message.contains("unknown location 999"), "{message}");
}

#[test]
fn building_without_road_entrance_is_named() {
    let gml = TINY.replace(
        r##"xlink:href="#13" rcr:neighbour="100"/>
        <gml:directedEdge orientation="+" xlink:href="#18"/>"##,
        r##"xlink:href="#13"/>
        <gml:directedEdge orientation="+" xlink:href="#18"/>"##,
    );
    let (file, line, message) = format_error(robocup::parse(&gml, Some(TINY_SCENARIO), 1.0));
    assert_eq!(file, robocup::SCENARIO_LABEL);
    assert_eq!(line, line_of(TINY_SCENARIO, "refuge"));
    assert!(
        message.contains("refuge-0") && message.contains("building 200"),
        "{message}"
    );
    assert!(message.contains("no entrance"), "{message}");
}

#[test]
fn malformed_xml_is_an_xml_error_with_its_line() {
    let cut = &TINY[..TINY.find("</rcr:edgelist>").unwrap()];
    let gml = format!("{cut}</rcr:nodelist>\n</rcr:map>\n");
    match robocup::parse(&gml, None, 1.0) {
        Err(RobocupError::Xml {
            file,
            line,
            message,
        }) => {
            assert_eq!(file, robocup::GML_LABEL);
            // The stray close tag is on the last line but one.
            assert_eq!(line as usize, gml.lines().count() - 1, "{message}");
            assert!(message.contains("rcr:edgelist"), "{message}");
        }
        other => panic!("expected an XML error, got {other:?}"),
    }
    match robocup::parse(TINY, Some("<scenario:scenario>"), 1.0) {
        Err(RobocupError::Xml { file, .. }) => assert_eq!(file, robocup::SCENARIO_LABEL),
        other => panic!("expected an XML error, got {other:?}"),
    }
}

#[test]
fn load_names_files_by_path() {
    let dir = std::env::temp_dir().join(format!("itags-robocup-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let map_path = dir.join("map.gml");
    std::fs::write(&map_path, TINY).unwrap();
    let map = robocup::load(&map_path, 1.0).unwrap();
    assert!(map.places.is_empty());
    std::fs::write(
        dir.join("scenario.xml"),
        TINY_SCENARIO.replace("101", "nowhere"),
    )
    .unwrap();
    let (file, _, message) = format_error(robocup::load(&map_path, 1.0));
    assert_eq!(file, dir.join("scenario.xml").display().to_string());
    assert!(message.contains("nowhere"), "{message}");
    std::fs::write(dir.join("scenario.xml"), TINY_SCENARIO).unwrap();
    assert_eq!(robocup::load(&map_path, 1.0).unwrap().places.len(), 5);
    let missing = dir.join("absent.gml");
    assert!(matches!(
        robocup::load(&missing, 1.0),
        Err(RobocupError::Io { path, .. }) if path == missing
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A synthetic city: `n` x `n` square buildings of side 20 in a grid of
/// pitch 30, each bordered by roads 10 wide cut into intersections and
/// segments, with shared edges and one scenario civilian per `n` buildings
/// plus one at every `n`-th road. Returns the map text, the scenario and
/// the number of roads.
fn synthetic_city(n: usize) -> (String, String, usize) {
    const P: f64 = 30.0;
    const H: f64 = 5.0;
    let coords: Vec<f64> = (0..=n)
        .flat_map(|i| [i as f64 * P - H, i as f64 * P + H])
        .collect();
    let m = coords.len();
    let node = |ix: usize, iy: usize| iy * m + ix;
    let mut gml = String::with_capacity(8 << 20);
    gml.push_str(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<rcr:map xmlns:rcr=\"urn:roborescue:map:gml\" \
         xmlns:xlink=\"http://www.w3.org/1999/xlink\" xmlns:gml=\"http://www.opengis.net/gml\">\n  <rcr:nodelist>\n",
    );
    for iy in 0..m {
        for ix in 0..m {
            writeln!(
                gml,
                "    <gml:Node gml:id=\"{}\">\n      <gml:pointProperty>\n        <gml:Point>\n          \
                 <gml:coordinates>{:.3},{:.3}</gml:coordinates>\n        </gml:Point>\n      </gml:pointProperty>\n    </gml:Node>",
                node(ix, iy),
                coords[ix],
                coords[iy]
            )
            .unwrap();
        }
    }
    gml.push_str("  </rcr:nodelist>\n");

    // Faces as rectangles of the coordinate grid: (x0, y0, x1, y1) indices.
    let mut faces: Vec<(bool, String, [usize; 4])> = Vec::new();
    let mut id = m * m;
    let mut next_id = || {
        id += 1;
        id.to_string()
    };
    for j in 0..=n {
        for i in 0..=n {
            faces.push((true, next_id(), [2 * i, 2 * j, 2 * i + 1, 2 * j + 1]));
            if i < n {
                faces.push((true, next_id(), [2 * i + 1, 2 * j, 2 * i + 2, 2 * j + 1]));
            }
            if j < n {
                faces.push((true, next_id(), [2 * i, 2 * j + 1, 2 * i + 1, 2 * j + 2]));
            }
        }
    }
    let road_count = faces.len();
    let mut south_road: HashMap<(usize, usize), String> = HashMap::new();
    for (_, fid, r) in &faces {
        south_road.insert((r[0], r[3]), fid.clone());
    }
    for j in 0..n {
        for i in 0..n {
            faces.push((
                false,
                next_id(),
                [2 * i + 1, 2 * j + 1, 2 * i + 2, 2 * j + 2],
            ));
        }
    }

    let mut edges: HashMap<(usize, usize), String> = HashMap::new();
    let mut edge_text = String::with_capacity(4 << 20);
    let mut face_text = [String::new(), String::new()];
    for (is_road, fid, [x0, y0, x1, y1]) in &faces {
        let ring = [
            node(*x0, *y0),
            node(*x1, *y0),
            node(*x1, *y1),
            node(*x0, *y1),
        ];
        let entrance = if *is_road {
            None
        } else {
            south_road.get(&(*x0, *y0)).cloned()
        };
        let out = &mut face_text[usize::from(*is_road)];
        let tag = if *is_road { "road" } else { "building" };
        writeln!(out, "    <rcr:{tag} gml:id=\"{fid}\">\n      <gml:Face>").unwrap();
        for k in 0..4 {
            let (a, b) = (ring[k], ring[(k + 1) % 4]);
            let (orientation, eid) = match edges.get(&(b, a)) {
                Some(e) => ("-", e.clone()),
                None => {
                    let e = next_id();
                    writeln!(
                        edge_text,
                        "    <gml:Edge gml:id=\"{e}\">\n      <gml:directedNode orientation=\"-\" xlink:href=\"#{a}\"/>\n      \
                         <gml:directedNode orientation=\"+\" xlink:href=\"#{b}\"/>\n    </gml:Edge>"
                    )
                    .unwrap();
                    edges.insert((a, b), e.clone());
                    ("+", e)
                }
            };
            let neighbour = match (&entrance, k) {
                (Some(road), 0) => format!(" rcr:neighbour=\"{road}\""),
                _ => String::new(),
            };
            writeln!(
                out,
                "        <gml:directedEdge orientation=\"{orientation}\" xlink:href=\"#{eid}\"{neighbour}/>"
            )
            .unwrap();
        }
        writeln!(out, "      </gml:Face>\n    </rcr:{tag}>").unwrap();
    }
    gml.push_str("  <rcr:edgelist>\n");
    gml.push_str(&edge_text);
    gml.push_str("  </rcr:edgelist>\n  <rcr:buildinglist>\n");
    gml.push_str(&face_text[0]);
    gml.push_str("  </rcr:buildinglist>\n  <rcr:roadlist>\n");
    gml.push_str(&face_text[1]);
    gml.push_str("  </rcr:roadlist>\n</rcr:map>\n");

    let mut scenario =
        String::from("<scenario:scenario xmlns:scenario=\"urn:roborescue:map:scenario\">\n");
    for (_, fid, _) in faces.iter().step_by(n) {
        writeln!(
            scenario,
            "  <scenario:civilian scenario:location=\"{fid}\"/>"
        )
        .unwrap();
    }
    scenario.push_str("</scenario:scenario>\n");
    (gml, scenario, road_count)
}

#[test]
fn synthetic_city_parses_with_the_right_counts() {
    let n = 40;
    let (gml, scenario, roads) = synthetic_city(n);
    assert_eq!(roads, (n + 1) * (n + 1) + 2 * n * (n + 1));
    let map = robocup::parse(&gml, Some(&scenario), 1.0).unwrap();
    assert_eq!(map.roads.len(), roads);
    assert_eq!(map.buildings.len(), n * n);
    assert_eq!(map.roads.len(), gml.matches("<rcr:road ").count());
    assert_eq!(map.buildings.len(), gml.matches("<rcr:building ").count());
    let far = n as f64 * 30.0 + 5.0;
    assert_eq!(map.bounds.min, Point::new(-5.0, -5.0));
    assert_eq!(map.bounds.max, Point::new(far, far));
    assert_eq!(map.buildings[0].polygon.len(), 4);
    assert_eq!(
        map.places.len(),
        (roads + n * n).div_ceil(n),
        "one civilian per {n} areas"
    );
    for (name, p) in &map.places {
        assert_place_on_road(&map, name, *p);
    }
    // Area 5000 (every 40th is a civilian's) is building 39 of row 0,
    // [1175, 1195] x [5, 25]; its entrance is its south side, so its place
    // is the middle of the road segment [1175, 1195] x [-5, 5] below it.
    assert_eq!(
        map.buildings[5000 - roads].polygon[0],
        Point::new(1175.0, 5.0)
    );
    assert_near(map.places[5000 / n].1, Point::new(1185.0, 0.0));
}

#[test]
#[ignore = "timing: run with --release -- --ignored --nocapture"]
fn synthetic_city_parse_time() {
    let (gml, scenario, _) = synthetic_city(40);
    let mb = (gml.len() + scenario.len()) as f64 / 1e6;
    let runs = 5;
    let mut best = f64::INFINITY;
    let mut map = None;
    for _ in 0..runs {
        let start = std::time::Instant::now();
        map = Some(robocup::parse(&gml, Some(&scenario), 1.0).unwrap());
        best = best.min(start.elapsed().as_secs_f64());
    }
    let map = map.unwrap();
    println!(
        "synthetic city: {:.2} MB of GML + scenario, {} roads, {} buildings, {} places: best of {runs} parses {:.1} ms",
        mb,
        map.roads.len(),
        map.buildings.len(),
        map.places.len(),
        best * 1e3
    );
    // The whole load of a problem on that map (parse and validation), and
    // the ground free space built from it.
    let dir = std::env::temp_dir().join(format!("itags-city-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("map.gml"), &gml).unwrap();
    std::fs::write(dir.join("scenario.xml"), &scenario).unwrap();
    let (place, _) = &map.places[0];
    let problem = format!(
        r#"{{"format": "itags-problem/1", "name": "city", "traits": ["t"],
        "map": {{"file": "map.gml", "format": "robocup-gml"}},
        "species": [{{"name": "car", "traits": {{"t": 1}}, "speed": 1, "radius": 0.5, "space": "ground"}}],
        "robots": [{{"name": "c", "species": "car", "at": "{place}"}}],
        "tasks": [{{"name": "x", "requires": {{"t": 1}}, "duration": 1, "from": "{place}"}}]}}"#
    );
    std::fs::write(dir.join("problem.json"), problem).unwrap();
    let start = std::time::Instant::now();
    let (p, _) = itags::problem::Problem::load(&dir.join("problem.json")).unwrap();
    let load = start.elapsed().as_secs_f64();
    let start = std::time::Instant::now();
    let (spaces, _) = itags::motion::free_spaces(&p);
    let build = start.elapsed().as_secs_f64();
    println!(
        "problem load (parse + validate) {:.1} ms; ground free space {:.1} ms ({} corners)",
        load * 1e3,
        build * 1e3,
        spaces[0].corners().len()
    );
    std::fs::remove_dir_all(&dir).ok();
}
