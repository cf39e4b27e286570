//! Import of RoboCup Rescue city maps (`map.gml`) and their scenarios
//! (`scenario.xml`).
//!
//! The RoboCup Rescue simulation league publishes city maps with agents,
//! victims and refuges placed in them: ready-made disaster-response settings
//! for ITAGS problems. This module turns such a map into road and building
//! polygons, and each scenario entity into a named place where a ground robot
//! can stand, always strictly inside a road.
//!
//! A map is a list of nodes (points), edges (pairs of nodes) and areas
//! (roads and buildings), each area a face walked along directed edges. An
//! edge of a face may name the area on its other side (`rcr:neighbour`):
//! that is where agents pass, so a building's entrance is an edge naming a
//! road.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use roxmltree::{Document, Node};

use crate::geometry::{
    LENGTH_EPS, Point, Rect, RingDefect, check_ring, ring_boundary_distance, ring_contains,
    ring_edges, signed_area,
};

/// The file label errors carry for the map text given to [`parse`].
pub const GML_LABEL: &str = "<gml>";
/// The file label errors carry for the scenario text given to [`parse`].
pub const SCENARIO_LABEL: &str = "<scenario>";

/// Distance from the boundary (map units, after scaling) that a road's
/// centroid must keep to be used as the road's place.
pub const CENTROID_CLEARANCE: f64 = 1.0;

/// A road or a building: its id in the map and its outline, a simple ring
/// (not closed: the first point is not repeated at the end).
#[derive(Clone, Debug, PartialEq)]
pub struct Area {
    /// The area's `gml:id` in the map file; a problem that loads the map
    /// names its obstacles `building-<id>` and its regions `road-<id>`.
    pub id: String,
    /// The outline in map units (file coordinates times the scale), either
    /// orientation.
    pub polygon: Vec<Point>,
}

/// A RoboCup Rescue map, scaled, with the places of its scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct RobocupMap {
    /// The bounding box of all nodes.
    pub bounds: Rect,
    /// In file order.
    pub roads: Vec<Area>,
    /// In file order.
    pub buildings: Vec<Area>,
    /// One per scenario entity, in scenario order, named `<kind>-<k>`
    /// (`refuge-0`, `civilian-3`, ...), each strictly inside a road. Empty
    /// without a scenario.
    pub places: Vec<(String, Point)>,
}

impl RobocupMap {
    /// The map as bounds, obstacles and regions: buildings block `ground`,
    /// roads confine it (the air is free inside the bounds).
    pub fn geometry(&self, ground: super::SpaceId) -> super::PolygonMap {
        super::PolygonMap {
            bounds: self.bounds,
            obstacles: self
                .buildings
                .iter()
                .map(|b| super::Obstacle {
                    name: Some(format!("building-{}", b.id)),
                    polygon: b.polygon.clone(),
                    blocks: vec![ground],
                })
                .collect(),
            regions: self
                .roads
                .iter()
                .map(|r| super::Region {
                    name: Some(format!("road-{}", r.id)),
                    polygon: r.polygon.clone(),
                    spaces: vec![ground],
                })
                .collect(),
        }
    }
}

/// Why a map or scenario could not be read.
#[derive(Debug, thiserror::Error)]
pub enum RobocupError {
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file that could not be read: the map, or its `scenario.xml`.
        path: PathBuf,
        /// What the operating system reported.
        #[source]
        source: std::io::Error,
    },
    /// The text is not well-formed XML.
    #[error("{file}:{line}: malformed XML: {message}")]
    Xml {
        /// The path, or [`GML_LABEL`] / [`SCENARIO_LABEL`] for text given to
        /// [`parse`].
        file: String,
        /// The line of the error, from 1.
        line: u32,
        /// The XML parser's description of the error.
        message: String,
    },
    /// Well-formed XML that is not a usable map or scenario.
    #[error("{file}:{line}: {message}")]
    Format {
        /// The path, or [`GML_LABEL`] / [`SCENARIO_LABEL`] for text given to
        /// [`parse`].
        file: String,
        /// The line of the element at fault, from 1.
        line: u32,
        /// What is wrong with the element, e.g. a face that is not a simple
        /// polygon.
        message: String,
    },
    /// The scale factor is not a positive finite number.
    #[error("scale must be a positive finite number, not {scale}")]
    Scale {
        /// The scale given.
        scale: f64,
    },
}

impl RobocupError {
    fn relabel(self, gml: &Path, scenario: &Path) -> RobocupError {
        let rename = |file: String| match file.as_str() {
            GML_LABEL => gml.display().to_string(),
            SCENARIO_LABEL => scenario.display().to_string(),
            _ => file,
        };
        match self {
            RobocupError::Xml {
                file,
                line,
                message,
            } => RobocupError::Xml {
                file: rename(file),
                line,
                message,
            },
            RobocupError::Format {
                file,
                line,
                message,
            } => RobocupError::Format {
                file: rename(file),
                line,
                message,
            },
            other => other,
        }
    }
}

/// Reads a map from GML text and, when given, its scenario.
///
/// Every coordinate is multiplied by `scale` (RoboCup maps are often in
/// millimetres: pass 0.001 for metres).
///
/// A scenario place at a road lies at the road's centroid when that is
/// inside the road and at least [`CENTROID_CLEARANCE`] from its boundary;
/// otherwise at the point farthest from the boundary among the midpoints of
/// the chords that horizontal and vertical lines cut from the road (lines
/// through the centroid and halfway between consecutive distinct vertex
/// coordinates). A place at a building lies in the road beyond the
/// building's first entrance onto a road: on the ray from the entrance
/// edge's midpoint, perpendicular to it and away from the building, at the
/// midpoint of the first chord the ray cuts from the road (falling back to
/// the road's own point if the ray misses the road, as it can only when
/// building and road do not touch).
pub fn parse(gml: &str, scenario: Option<&str>, scale: f64) -> Result<RobocupMap, RobocupError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(RobocupError::Scale { scale });
    }
    let doc = read_xml(gml, GML_LABEL)?;
    let map = read_map(&Source::new(&doc, GML_LABEL), scale)?;
    let places = match scenario {
        Some(text) => {
            let doc = read_xml(text, SCENARIO_LABEL)?;
            read_places(&Source::new(&doc, SCENARIO_LABEL), &map)?
        }
        None => Vec::new(),
    };
    Ok(RobocupMap {
        bounds: map.bounds,
        roads: map.roads.into_iter().map(|f| f.area).collect(),
        buildings: map.buildings.into_iter().map(|f| f.area).collect(),
        places,
    })
}

/// Reads `path` and, when present, `scenario.xml` in the same folder.
///
/// See [`parse`]; errors name the files by their paths.
pub fn load(path: &Path, scale: f64) -> Result<RobocupMap, RobocupError> {
    let gml = crate::files::read_text(path).map_err(|source| RobocupError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let scenario_path = path.parent().unwrap_or(Path::new(".")).join("scenario.xml");
    let scenario = match crate::files::read_text(&scenario_path) {
        Ok(text) => Some(text),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(source) => {
            return Err(RobocupError::Io {
                path: scenario_path,
                source,
            });
        }
    };
    parse(&gml, scenario.as_deref(), scale).map_err(|e| e.relabel(path, &scenario_path))
}

/// Elements nested deeper than this are refused before parsing: the XML
/// parser recurses per level and would overflow the stack (a map nests a
/// dozen levels).
const MAX_XML_DEPTH: usize = 1000;

/// The line of the first element nested deeper than `max`, if any. Counts
/// tags only (comments, declarations and self-closing tags do not nest).
fn too_deep(text: &str, max: usize) -> Option<u32> {
    let (mut depth, mut line) = (0usize, 1u32);
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'\n' => line += 1,
            b'<' => match bytes.get(i + 1) {
                Some(b'/') => depth = depth.saturating_sub(1),
                Some(b'?' | b'!') => {}
                _ => {
                    let end = text[i..].find('>').map_or(bytes.len(), |e| i + e);
                    if !text[i..end].ends_with('/') {
                        depth += 1;
                        if depth > max {
                            return Some(line);
                        }
                    }
                }
            },
            _ => {}
        }
        i += 1;
    }
    None
}

fn read_xml<'t>(text: &'t str, file: &str) -> Result<Document<'t>, RobocupError> {
    if let Some(line) = too_deep(text, MAX_XML_DEPTH) {
        return Err(RobocupError::Xml {
            file: file.to_string(),
            line,
            message: format!("elements are nested more than {MAX_XML_DEPTH} deep"),
        });
    }
    Document::parse(text).map_err(|e| RobocupError::Xml {
        file: file.to_string(),
        line: e.pos().row,
        message: e.to_string(),
    })
}

struct Source<'d, 't> {
    doc: &'d Document<'t>,
    file: &'static str,
}

impl<'d, 't> Source<'d, 't> {
    fn new(doc: &'d Document<'t>, file: &'static str) -> Self {
        Source { doc, file }
    }

    fn line(&self, node: Node) -> u32 {
        self.doc.text_pos_at(node.range().start).row
    }

    fn error(&self, node: Node, message: String) -> RobocupError {
        RobocupError::Format {
            file: self.file.to_string(),
            line: self.line(node),
            message,
        }
    }
}

fn is(node: &Node, local: &str) -> bool {
    node.is_element() && node.tag_name().name() == local
}

/// An attribute by local name, whatever its namespace (maps differ in how
/// they qualify `id`, `href` and `neighbour`).
fn attr<'a>(node: Node<'a, '_>, local: &str) -> Option<&'a str> {
    node.attributes()
        .find(|a| a.name() == local)
        .map(|a| a.value())
}

fn required_id<'a>(src: &Source, node: Node<'a, '_>, what: &str) -> Result<&'a str, RobocupError> {
    match attr(node, "id").map(str::trim) {
        Some(id) if !id.is_empty() => Ok(id),
        _ => Err(src.error(node, format!("{what} without a gml:id"))),
    }
}

fn reference<'a>(
    src: &Source,
    node: Node<'a, '_>,
    owner: &str,
    what: &str,
) -> Result<&'a str, RobocupError> {
    match attr(node, "href").map(|h| h.trim().trim_start_matches('#')) {
        Some(r) if !r.is_empty() => Ok(r),
        _ => Err(src.error(
            node,
            format!("{owner}: a gml:{what} without an xlink:href reference"),
        )),
    }
}

fn parse_point(text: &str) -> Option<Point> {
    let mut parts = text.trim().split(',');
    let x = parts.next()?.trim().parse::<f64>().ok()?;
    let y = parts.next()?.trim().parse::<f64>().ok()?;
    if parts.next().is_some() || !x.is_finite() || !y.is_finite() {
        return None;
    }
    Some(Point::new(x, y))
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Road,
    Building,
}

struct Side<'a> {
    neighbour: Option<&'a str>,
    from: Point,
    to: Point,
}

struct Face<'a> {
    area: Area,
    sides: Vec<Side<'a>>,
}

struct Graph<'a> {
    node_ids: Vec<&'a str>,
    points: Vec<Point>,
    nodes: HashMap<&'a str, usize>,
    edges: HashMap<&'a str, (usize, usize)>,
}

struct Parsed<'a> {
    bounds: Rect,
    roads: Vec<Face<'a>>,
    buildings: Vec<Face<'a>>,
    areas: HashMap<&'a str, (Kind, usize)>,
}

fn read_map<'a>(src: &Source<'a, '_>, scale: f64) -> Result<Parsed<'a>, RobocupError> {
    let root = src.doc.root_element();
    let (mut nodes, mut edges, mut areas) = (Vec::new(), Vec::new(), Vec::new());
    for n in root.descendants().filter(Node::is_element) {
        match n.tag_name().name() {
            "Node" => nodes.push(n),
            "Edge" => edges.push(n),
            "road" => areas.push((Kind::Road, n)),
            "building" => areas.push((Kind::Building, n)),
            _ => {}
        }
    }
    if nodes.is_empty() {
        return Err(src.error(root, "the map has no gml:Node".to_string()));
    }
    let mut graph = Graph {
        node_ids: Vec::with_capacity(nodes.len()),
        points: Vec::with_capacity(nodes.len()),
        nodes: HashMap::with_capacity(nodes.len()),
        edges: HashMap::with_capacity(edges.len()),
    };
    for n in nodes {
        let id = required_id(src, n, "a gml:Node")?;
        let coords = n
            .descendants()
            .find(|c| is(c, "coordinates"))
            .ok_or_else(|| src.error(n, format!("node {id} has no gml:coordinates")))?;
        let text = coords.text().unwrap_or("");
        let p = parse_point(text)
            .map(|p| Point::new(p.x * scale, p.y * scale))
            .filter(|p| p.is_finite())
            .ok_or_else(|| {
                src.error(
                    coords,
                    format!(
                        "node {id}: cannot read coordinates {:?} (expected \"x,y\")",
                        text.trim()
                    ),
                )
            })?;
        if graph.nodes.insert(id, graph.points.len()).is_some() {
            return Err(src.error(n, format!("node id {id} is used twice")));
        }
        graph.node_ids.push(id);
        graph.points.push(p);
    }
    for e in edges {
        let id = required_id(src, e, "a gml:Edge")?;
        let ends: Vec<Node> = e.children().filter(|c| is(c, "directedNode")).collect();
        if ends.len() != 2 {
            return Err(src.error(
                e,
                format!("edge {id} has {} gml:directedNode, expected 2", ends.len()),
            ));
        }
        let mut ids = [0; 2];
        for (slot, end) in ids.iter_mut().zip(&ends) {
            let r = reference(src, *end, &format!("edge {id}"), "directedNode")?;
            *slot = *graph
                .nodes
                .get(r)
                .ok_or_else(|| src.error(*end, format!("edge {id}: unknown node {r}")))?;
        }
        let reversed =
            attr(ends[0], "orientation") == Some("+") && attr(ends[1], "orientation") == Some("-");
        let pair = if reversed {
            (ids[1], ids[0])
        } else {
            (ids[0], ids[1])
        };
        if graph.edges.insert(id, pair).is_some() {
            return Err(src.error(e, format!("edge id {id} is used twice")));
        }
    }
    let mut parsed = Parsed {
        bounds: bounding_box(&graph.points),
        roads: Vec::new(),
        buildings: Vec::new(),
        areas: HashMap::with_capacity(areas.len()),
    };
    for (kind, node) in areas {
        let face = read_face(src, &graph, node, kind)?;
        let list = match kind {
            Kind::Road => &mut parsed.roads,
            Kind::Building => &mut parsed.buildings,
        };
        let id = attr(node, "id").map(str::trim).unwrap_or_default();
        if parsed.areas.insert(id, (kind, list.len())).is_some() {
            return Err(src.error(node, format!("area id {id} is used twice")));
        }
        list.push(face);
    }
    Ok(parsed)
}

fn bounding_box(points: &[Point]) -> Rect {
    let mut min = points[0];
    let mut max = points[0];
    for p in points {
        min = Point::new(min.x.min(p.x), min.y.min(p.y));
        max = Point::new(max.x.max(p.x), max.y.max(p.y));
    }
    Rect { min, max }
}

fn read_face<'a>(
    src: &Source<'a, '_>,
    graph: &Graph<'a>,
    node: Node<'a, '_>,
    kind: Kind,
) -> Result<Face<'a>, RobocupError> {
    let what = match kind {
        Kind::Road => "road",
        Kind::Building => "building",
    };
    let id = required_id(src, node, &format!("a rcr:{what}"))?;
    let owner = format!("{what} {id}");
    let face = node
        .descendants()
        .find(|c| is(c, "Face"))
        .ok_or_else(|| src.error(node, format!("{owner} has no gml:Face")))?;
    let mut walk: Vec<(&str, Node, usize, usize)> = Vec::new();
    let mut sides = Vec::new();
    for de in face.children().filter(|c| is(c, "directedEdge")) {
        let r = reference(src, de, &owner, "directedEdge")?;
        let &(a, b) = graph
            .edges
            .get(r)
            .ok_or_else(|| src.error(de, format!("{owner}: unknown edge {r}")))?;
        let (from, to) = match attr(de, "orientation").map(str::trim) {
            None | Some("+") => (a, b),
            Some("-") => (b, a),
            Some(o) => {
                return Err(src.error(
                    de,
                    format!("{owner}: edge {r} has orientation {o:?}, expected \"+\" or \"-\""),
                ));
            }
        };
        if let Some(&(prev, _, _, end)) = walk.last() {
            if !joins(graph, end, from) {
                return Err(src.error(
                    de,
                    format!(
                        "{owner}: edge {prev} ends at node {} but the next edge {r} starts at node {}",
                        graph.node_ids[end], graph.node_ids[from]
                    ),
                ));
            }
        }
        let neighbour = attr(de, "neighbour")
            .map(str::trim)
            .filter(|n| !n.is_empty());
        sides.push(Side {
            neighbour,
            from: graph.points[from],
            to: graph.points[to],
        });
        walk.push((r, de, from, to));
    }
    let (Some(&(first, _, start, _)), Some(&(last, last_node, _, end))) =
        (walk.first(), walk.last())
    else {
        return Err(src.error(
            face,
            format!("{owner}: the gml:Face has no gml:directedEdge"),
        ));
    };
    if !joins(graph, end, start) {
        return Err(src.error(
            last_node,
            format!(
                "{owner}: the face does not close: the last edge {last} ends at node {} but the first edge {first} starts at node {}",
                graph.node_ids[end], graph.node_ids[start]
            ),
        ));
    }
    let mut polygon: Vec<Point> = Vec::with_capacity(walk.len());
    for &(_, _, from, _) in &walk {
        let p = graph.points[from];
        if polygon.last() != Some(&p) {
            polygon.push(p);
        }
    }
    while polygon.len() > 1 && polygon.first() == polygon.last() {
        polygon.pop();
    }
    check_ring(&polygon).map_err(|defect| {
        src.error(
            node,
            format!(
                "{owner} is not a simple polygon: {}",
                describe(&polygon, &defect)
            ),
        )
    })?;
    Ok(Face {
        area: Area {
            id: id.to_string(),
            polygon,
        },
        sides,
    })
}

fn joins(graph: &Graph, end: usize, start: usize) -> bool {
    end == start || graph.points[end] == graph.points[start]
}

fn describe(ring: &[Point], defect: &RingDefect) -> String {
    let n = ring.len();
    let edge = |i: usize| format!("{}-{}", ring[i], ring[(i + 1) % n]);
    match *defect {
        RingDefect::TooFewPoints(k) => format!("it has only {k} distinct points"),
        RingDefect::NotFinite(i) => format!("point {i} is not finite"),
        RingDefect::RepeatedPoint { first, second } => format!(
            "it passes twice through {} (points {first} and {second})",
            ring[first]
        ),
        RingDefect::SelfIntersection { first, second } => format!(
            "its sides {} and {} cross or overlap",
            edge(first),
            edge(second)
        ),
        RingDefect::ZeroArea => "it has zero area".to_string(),
        RingDefect::TooSmall { area } => {
            format!("it encloses only {area:.2e} square map units (at most 1e-9)")
        }
    }
}

fn read_places(src: &Source, map: &Parsed) -> Result<Vec<(String, Point)>, RobocupError> {
    let mut counts: HashMap<&str, usize> = HashMap::new();
    let mut places = Vec::new();
    for el in src
        .doc
        .root_element()
        .descendants()
        .filter(Node::is_element)
    {
        let Some(location) = attr(el, "location").map(str::trim) else {
            continue;
        };
        let kind = el.tag_name().name();
        let k = counts.entry(kind).or_insert(0);
        let name = format!("{kind}-{k}");
        *k += 1;
        let entity = format!("{name} (scenario:{kind})");
        let point = match map.areas.get(location) {
            None => {
                return Err(src.error(
                    el,
                    format!(
                        "{entity}: unknown location {location} (no road or building has that id)"
                    ),
                ));
            }
            Some(&(Kind::Road, i)) => road_point(&map.roads[i].area.polygon),
            Some(&(Kind::Building, i)) => {
                let building = &map.buildings[i];
                let entrance = building.sides.iter().find_map(|s| {
                    let road = s.neighbour.and_then(|n| match map.areas.get(n) {
                        Some(&(Kind::Road, r)) => Some(r),
                        _ => None,
                    })?;
                    (s.from != s.to).then_some((s, road))
                });
                let Some((side, road)) = entrance else {
                    return Err(src.error(
                        el,
                        format!(
                            "{entity}: building {location} has no entrance onto a road (no edge with an rcr:neighbour naming a road)"
                        ),
                    ));
                };
                entrance_point(&building.area.polygon, side, &map.roads[road].area.polygon)
            }
        };
        places.push((name, point));
    }
    Ok(places)
}

fn centroid(ring: &[Point]) -> Point {
    let a = signed_area(ring);
    let (mut cx, mut cy) = (0.0, 0.0);
    let o = ring[0];
    for (p, q) in ring_edges(ring) {
        let (px, py, qx, qy) = (p.x - o.x, p.y - o.y, q.x - o.x, q.y - o.y);
        let cross = px * qy - qx * py;
        cx += (px + qx) * cross;
        cy += (py + qy) * cross;
    }
    Point::new(o.x + cx / (6.0 * a), o.y + cy / (6.0 * a))
}

/// A point strictly inside the road ring, well away from its boundary where
/// the road allows (see [`parse`]).
fn road_point(ring: &[Point]) -> Point {
    let c = centroid(ring);
    if ring_contains(ring, c) && ring_boundary_distance(ring, c) >= CENTROID_CLEARANCE {
        return c;
    }
    let mut candidates = Vec::new();
    chord_midpoints(ring, false, c, &mut candidates);
    chord_midpoints(ring, true, c, &mut candidates);
    let mut best: Option<(f64, Point)> = None;
    for m in candidates {
        if !ring_contains(ring, m) {
            continue;
        }
        let d = ring_boundary_distance(ring, m);
        if !matches!(best, Some((bd, _)) if bd >= d) {
            best = Some((d, m));
        }
    }
    best.map_or(c, |(_, m)| m)
}

/// Midpoints of the chords cut by horizontal lines (vertical ones when
/// `transpose`) through `through` and halfway between consecutive distinct
/// vertex coordinates.
fn chord_midpoints(ring: &[Point], transpose: bool, through: Point, out: &mut Vec<Point>) {
    let flip = |p: Point| {
        if transpose { Point::new(p.y, p.x) } else { p }
    };
    let pts: Vec<Point> = ring.iter().map(|&p| flip(p)).collect();
    let mut ys: Vec<f64> = pts.iter().map(|p| p.y).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    let mut lines = vec![flip(through).y];
    lines.extend(ys.windows(2).map(|w| (w[0] + w[1]) / 2.0));
    let mut xs = Vec::new();
    for y in lines {
        xs.clear();
        for (a, b) in ring_edges(&pts) {
            if (a.y > y) != (b.y > y) {
                xs.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
            }
        }
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            out.push(flip(Point::new((pair[0] + pair[1]) / 2.0, y)));
        }
    }
}

fn entrance_point(building: &[Point], side: &Side, road: &[Point]) -> Point {
    let (a, b) = (side.from, side.to);
    let len = a.distance(b);
    let (dx, dy) = ((b.x - a.x) / len, (b.y - a.y) / len);
    // The interior of a counter-clockwise ring is on the left of each side.
    let dir = if signed_area(building) > 0.0 {
        Point::new(dy, -dx)
    } else {
        Point::new(-dy, dx)
    };
    let origin = Point::new((a.x + b.x) / 2.0, (a.y + b.y) / 2.0);
    ray_chord_midpoint(road, origin, dir)
        .filter(|&p| ring_contains(road, p))
        .unwrap_or_else(|| road_point(road))
}

/// The midpoint of the first stretch of the ray `origin + t dir` (t > 0)
/// inside the ring.
fn ray_chord_midpoint(ring: &[Point], origin: Point, dir: Point) -> Option<Point> {
    let side = |p: Point| dir.x * (p.y - origin.y) - dir.y * (p.x - origin.x);
    let mut ts: Vec<f64> = Vec::new();
    for (a, b) in ring_edges(ring) {
        let (sa, sb) = (side(a), side(b));
        if (sa > 0.0) != (sb > 0.0) {
            let u = sa / (sa - sb);
            let q = Point::new(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y));
            ts.push((q.x - origin.x) * dir.x + (q.y - origin.y) * dir.y);
        }
    }
    ts.sort_by(f64::total_cmp);
    let (enter, exit) = ts
        .chunks_exact(2)
        .map(|w| (w[0], w[1]))
        .find(|&(_, exit)| exit > LENGTH_EPS)?;
    let t = (enter.max(0.0) + exit) / 2.0;
    Some(Point::new(origin.x + t * dir.x, origin.y + t * dir.y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_counted_by_tags() {
        let text = "<?xml version=\"1.0\"?>\n<!-- c --><a>\n<b/><c><d></d></c></a>";
        assert_eq!(too_deep(text, 3), None);
        assert_eq!(too_deep(text, 2), Some(3));
    }

    #[test]
    fn a_map_nested_too_deep_is_an_error_not_a_stack_overflow() {
        let depth = 20_000;
        let gml = format!("<m>{}{}</m>", "<x>".repeat(depth), "</x>".repeat(depth));
        match parse(&gml, None, 1.0) {
            Err(RobocupError::Xml { message, .. }) => {
                assert!(message.contains("nested more than 1000 deep"), "{message}")
            }
            other => panic!("{other:?}"),
        }
    }
}
