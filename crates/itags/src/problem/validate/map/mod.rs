//! The map: a map file or inline bounds, obstacles and regions; points
//! checked against it; why a robot cannot stand somewhere.

pub(super) mod rosmap;

use std::path::{Path, PathBuf};

use super::names::Names;
use super::{Checker, item_name, root};
use crate::geometry::{Point, Rect, num};
use crate::names::UnknownName;
use crate::problem::diagnostic::{Diagnostic, JsonPath, closest};
use crate::problem::file::{BoundsSpec, MapObject, MapSpec};
use crate::world::{Blocked, Map, MapFileFormat, MapSource, Obstacle, PolygonMap, Region, SpaceId};

/// What the map step found.
#[derive(Default)]
pub(super) struct MapOutcome {
    /// The map, when it has no errors.
    pub(super) map: Option<Map>,
    /// The part of it sound enough to check points against (even when other
    /// parts have errors).
    pub(super) checkable: Option<PolygonMap>,
    /// Places that a map file defines.
    pub(super) places: Vec<(String, Point)>,
    /// A ROS map's cells, to say which keep a robot from a point.
    pub(super) grid: Option<rosmap::GridCells>,
}

impl MapOutcome {
    /// A map with no errors, all of it checkable.
    pub(super) fn sound(
        map: Map,
        geometry: PolygonMap,
        places: Vec<(String, Point)>,
    ) -> MapOutcome {
        MapOutcome {
            map: Some(map),
            checkable: Some(geometry),
            places,
            grid: None,
        }
    }
}

/// An inline map's obstacles and regions, each with whether its polygon and
/// spaces are sound.
type Areas = (Vec<(Obstacle, bool)>, Vec<(Region, bool)>);

/// Why point `p` is too far from the origin for the solver, or None.
pub(super) fn too_far(p: Point) -> Option<String> {
    use crate::problem::ranges::{COORDINATE, num};
    (p.x.abs() > COORDINATE || p.y.abs() > COORDINATE).then(|| {
        format!(
            "point ({}, {}) is farther than {} m from the origin in x or y",
            num(p.x),
            num(p.y),
            num(COORDINATE)
        )
    })
}

/// Checks a point is finite and, when the map has bounds, inside them.
pub(super) fn check_point(
    c: &mut Checker,
    p: Point,
    bounds: Option<Rect>,
    path: &JsonPath,
    item: &str,
) -> bool {
    if !p.is_finite() {
        c.error(Diagnostic::error(path.clone(), "point is not finite").item(item));
        return false;
    }
    if let Some(why) = too_far(p) {
        c.error(
            Diagnostic::error(path.clone(), why)
                .item(item)
                .help(super::RANGES_HELP),
        );
        return false;
    }
    if let Some(b) = bounds {
        if !b.contains_disc(p, 0.0) {
            c.error(
                Diagnostic::error(
                    path.clone(),
                    format!("point {p} is outside the map bounds {} to {}", b.min, b.max),
                )
                .item(item)
                .help("move the point inside map.bounds or enlarge the bounds"),
            );
            return false;
        }
    }
    true
}

/// The map, when it has no errors, and the part of an inline map that is
/// sound enough to check points against (valid bounds, valid obstacles and
/// regions) even when other parts have errors.
pub(super) fn map(c: &mut Checker, spec: &MapSpec, base: Option<&Path>) -> MapOutcome {
    let o: &MapObject = match spec {
        MapSpec::Open => {
            return MapOutcome {
                map: Some(Map::Open),
                ..MapOutcome::default()
            };
        }
        MapSpec::Object(o) => o,
    };
    if let Some(ros) = &o.ros {
        return rosmap::ros_map(c, o, ros, base);
    }
    for (key, given) in [
        ("blocks", o.blocks.is_some()),
        ("unknown", o.unknown.is_some()),
        ("convention", o.convention.is_some()),
    ] {
        if given {
            c.error(
                Diagnostic::error(
                    root().key("map").key(key),
                    format!("\"{key}\" is only read with a ROS map (\"ros\")"),
                )
                .help("add \"ros\": \"map.yaml\", or remove the key"),
            );
        }
    }
    match &o.file {
        Some(file) => map_file(c, o, file, base),
        None => inline_map(c, o),
    }
}

/// A map that refers to a map file: the file loaded, its buildings as
/// obstacles and its roads as regions of the ground space.
fn map_file(c: &mut Checker, o: &MapObject, file: &str, base: Option<&Path>) -> MapOutcome {
    let path = root().key("map");
    let Some((format, resolved, scale)) = map_file_source(c, o, file, base) else {
        return MapOutcome::default();
    };
    let loaded = match format {
        MapFileFormat::RobocupGml => crate::world::robocup::load(&resolved, scale),
    };
    let m = match loaded {
        Ok(m) => m,
        Err(e) => {
            c.error(
                Diagnostic::error(path.key("file"), format!("cannot load the map: {e}"))
                    .help("fix the map file or refer to another one"),
            );
            return MapOutcome::default();
        }
    };
    if let Some(why) = too_far(m.bounds.min).or_else(|| too_far(m.bounds.max)) {
        c.error(
            Diagnostic::error(path.key("file"), format!("the map's extent: {why}"))
                .help("scale the map down with \"scale\" (0.001 for millimetres)"),
        );
        return MapOutcome::default();
    }
    let geometry = m.geometry(c.space("ground"));
    let map = Map::File {
        file: file.to_string(),
        path: resolved,
        source: MapSource::RobocupGml { scale: o.scale },
        geometry: geometry.clone(),
    };
    MapOutcome::sound(map, geometry, m.places)
}

/// Checks how a map file is referred to: alone, with a known format and a
/// positive scale, and existing. Returns the format, the resolved path and
/// the scale when all is well.
fn map_file_source(
    c: &mut Checker,
    o: &MapObject,
    file: &str,
    base: Option<&Path>,
) -> Option<(MapFileFormat, PathBuf, f64)> {
    let path = root().key("map");
    let mut ok = true;
    if o.bounds.is_some() || !o.obstacles.is_empty() || !o.regions.is_empty() {
        c.error(
            Diagnostic::error(
                path.key("file"),
                "a map file cannot be combined with bounds, obstacles or regions",
            )
            .help("either reference a map file or describe the map inline"),
        );
        ok = false;
    }
    let format = match o.format.as_deref().map(str::parse::<MapFileFormat>) {
        Some(Ok(format)) => Some(format),
        Some(Err(UnknownName { given, known, .. })) => {
            let help = if given.to_lowercase().contains("ros") {
                "a ROS map_server map is written \"map\": {\"ros\": \"map.yaml\"}, without \"file\" and \"format\"".to_string()
            } else {
                format!("known map formats: {}", known.join(", "))
            };
            c.error(
                Diagnostic::error(
                    path.key("format"),
                    format!("unknown map format \"{given}\""),
                )
                .help(help),
            );
            None
        }
        None => {
            c.error(
                Diagnostic::error(path.clone(), "map file without \"format\"")
                    .help("add \"format\": \"robocup-gml\""),
            );
            None
        }
    };
    let scale = o.scale.unwrap_or(1.0);
    if !(scale.is_finite() && scale > 0.0) {
        c.error(
            Diagnostic::error(
                path.key("scale"),
                format!("scale is {}; it must be greater than 0", num(scale)),
            )
            .help("scale multiplies the map file's coordinates, e.g. 0.001 for millimetres"),
        );
        ok = false;
    }
    let resolved = base.map_or_else(|| Path::new(file).to_path_buf(), |b| b.join(file));
    if !resolved.is_file() {
        c.error(
            Diagnostic::error(
                path.key("file"),
                format!("map file {} does not exist", resolved.display()),
            )
            .help("paths are relative to the problem file's folder"),
        );
        ok = false;
    }
    let format = format.filter(|_| ok)?;
    Some((format, resolved, scale))
}

/// A map given inline: bounds, obstacles and regions.
fn inline_map(c: &mut Checker, o: &MapObject) -> MapOutcome {
    let path = root().key("map");
    if o.format.is_some() {
        c.error(
            Diagnostic::error(path.key("format"), "\"format\" given without \"file\"")
                .help("add the map \"file\", or remove \"format\""),
        );
    }
    let Some(b) = &o.bounds else {
        c.error(
            Diagnostic::error(path, "map has no \"bounds\"").help(
                "add \"bounds\": {\"min\": [x, y], \"max\": [x, y]}, or use \"map\": \"open\"",
            ),
        );
        return MapOutcome::default();
    };
    let far = too_far(b.min).or_else(|| too_far(b.max));
    if let Some(why) = &far {
        c.error(
            Diagnostic::error(path.key("bounds"), format!("bounds: {why}"))
                .help(super::RANGES_HELP),
        );
    }
    let bounds_ok = far.is_none()
        && b.min.is_finite()
        && b.max.is_finite()
        && b.min.x < b.max.x
        && b.min.y < b.max.y;
    if !bounds_ok && far.is_none() {
        c.error(
            Diagnostic::error(
                path.key("bounds"),
                format!("bounds {} to {} are empty or not finite", b.min, b.max),
            )
            .help("min must be smaller than max in both x and y"),
        );
    }
    let (obstacles, regions) = areas(c, o, &path);
    inline_outcome(b, bounds_ok, obstacles, regions)
}

/// Checks the obstacles and regions of an inline map, then their names.
/// Each comes with whether its polygon and spaces are sound.
fn areas(c: &mut Checker, o: &MapObject, path: &JsonPath) -> Areas {
    let obstacles: Vec<(Obstacle, bool)> = o
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, ob)| {
            let (polygon, blocks, sound) =
                area(c, path, "obstacles", i, &ob.name, &ob.polygon, &ob.blocks);
            let name = ob.name.clone();
            (
                Obstacle {
                    name,
                    polygon,
                    blocks,
                },
                sound,
            )
        })
        .collect();
    let regions: Vec<(Region, bool)> = o
        .regions
        .iter()
        .enumerate()
        .map(|(i, rg)| {
            let (polygon, spaces, sound) =
                area(c, path, "regions", i, &rg.name, &rg.polygon, &rg.spaces);
            let name = rg.name.clone();
            (
                Region {
                    name,
                    polygon,
                    spaces,
                },
                sound,
            )
        })
        .collect();
    for (key, kind, names) in [
        (
            "obstacles",
            "obstacle",
            o.obstacles
                .iter()
                .map(|x| x.name.as_deref())
                .collect::<Vec<_>>(),
        ),
        (
            "regions",
            "region",
            o.regions.iter().map(|x| x.name.as_deref()).collect(),
        ),
    ] {
        let named = names
            .iter()
            .enumerate()
            .filter_map(|(i, n)| Some((path.key(key).index(i).key("name"), (*n)?)));
        Names::build(kind, named, &mut c.diags);
    }
    (obstacles, regions)
}

/// The outcome of an inline map with bounds: the map when all is sound,
/// else the sound part when the bounds are.
fn inline_outcome(
    b: &BoundsSpec,
    bounds_ok: bool,
    obstacles: Vec<(Obstacle, bool)>,
    regions: Vec<(Region, bool)>,
) -> MapOutcome {
    let ok = bounds_ok && obstacles.iter().all(|(_, s)| *s) && regions.iter().all(|(_, s)| *s);
    let all_regions_sound = regions.iter().all(|(_, s)| *s);
    let sound_obstacles: Vec<Obstacle> = obstacles
        .iter()
        .filter(|(_, s)| *s)
        .map(|(o, _)| o.clone())
        .collect();
    let obstacles: Vec<Obstacle> = obstacles.into_iter().map(|(o, _)| o).collect();
    let regions: Vec<Region> = regions.into_iter().map(|(r, _)| r).collect();
    let full = PolygonMap {
        bounds: Rect {
            min: b.min,
            max: b.max,
        },
        obstacles,
        regions,
    };
    if ok {
        return MapOutcome::sound(Map::Polygons(full.clone()), full, Vec::new());
    }
    let checkable = bounds_ok.then(|| PolygonMap {
        bounds: full.bounds,
        obstacles: sound_obstacles,
        // Without a broken region, sound points could look outside every
        // region; check regions only when all are sound.
        regions: if all_regions_sound {
            full.regions.clone()
        } else {
            Vec::new()
        },
    });
    MapOutcome {
        checkable,
        ..MapOutcome::default()
    }
}

/// Checks one obstacle or region (`key` is `"obstacles"` or `"regions"`):
/// its polygon, its list of spaces and, with the others, its name. Returns
/// the polygon, the spaces and whether both are sound.
fn area(
    c: &mut Checker,
    map: &JsonPath,
    key: &'static str,
    i: usize,
    name: &Option<String>,
    polygon: &[Point],
    spaces: &[String],
) -> (Vec<Point>, Vec<SpaceId>, bool) {
    let (kind, spaces_key) = match key {
        "obstacles" => ("obstacle", "blocks"),
        _ => ("region", "spaces"),
    };
    let path = map.key(key).index(i);
    let item = name
        .as_ref()
        .map_or_else(|| format!("{kind} {i}"), |n| item_name(kind, n));
    let polygon_ok = c.polygon(polygon, path.clone(), &item);
    let spaces = spaces_list(c, spaces, path.key(spaces_key), &item, spaces_key);
    let sound = polygon_ok && spaces.is_some();
    (polygon.to_vec(), spaces.unwrap_or_default(), sound)
}

/// The spaces an obstacle blocks or a region belongs to; a space no species
/// moves in is allowed but warned about.
pub(super) fn spaces_list(
    c: &mut Checker,
    names: &[String],
    path: JsonPath,
    item: &str,
    key: &str,
) -> Option<Vec<SpaceId>> {
    if names.is_empty() {
        c.error(
            Diagnostic::error(path, format!("\"{key}\" is empty"))
                .item(item)
                .help("name at least one space, e.g. [\"ground\"]"),
        );
        return None;
    }
    let species_spaces: Vec<&str> = c.file.species.iter().map(|s| s.space.as_str()).collect();
    let mut out = Vec::new();
    for (k, name) in names.iter().enumerate() {
        if !species_spaces.contains(&name.as_str()) {
            let mut d = Diagnostic::warning(
                path.index(k),
                format!("no species moves in space \"{name}\""),
            )
            .item(item);
            if let Some(s) = closest(name, species_spaces.iter().copied()) {
                d = d.help(format!("did you mean \"{s}\"?"));
            }
            c.diags.push(d);
        }
        let id = c.space(name);
        if !out.contains(&id) {
            out.push(id);
        }
    }
    Some(out)
}

/// Why a robot of `radius` moving in `space` cannot stand at `p` where `b`
/// says, in words; on a ROS map (`grid`), which cells keep it away.
pub(super) fn blocked_reason(
    map: &PolygonMap,
    grid: Option<&rosmap::GridCells>,
    b: Blocked,
    p: Point,
    radius: f64,
    space: &str,
) -> String {
    if let (Blocked::Obstacle(_), Some(g)) = (b, grid) {
        return g.reason(p, radius);
    }
    match b {
        Blocked::OutsideBounds if radius > 0.0 => {
            format!("a disc of radius {radius} there leaves the map bounds")
        }
        Blocked::OutsideBounds => "it is outside the map bounds".to_string(),
        Blocked::Obstacle(i) => {
            let o = &map.obstacles[i];
            let name = o
                .name
                .as_ref()
                .map_or_else(|| format!("obstacle {i}"), |n| format!("obstacle \"{n}\""));
            if radius > 0.0 {
                format!("it is inside or within radius {radius} of {name}, which blocks {space}")
            } else {
                format!("it is inside {name}, which blocks {space}")
            }
        }
        Blocked::OutsideRegions => format!("it is outside every region of space {space}"),
    }
}
