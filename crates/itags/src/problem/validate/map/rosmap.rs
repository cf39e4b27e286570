//! A ROS map (`"map": {"ros": "map.yaml"}`): the YAML file and its image
//! read, the blocked cells become obstacles of the spaces they block; and,
//! for messages, which cells keep a robot from a point.

use std::path::{Path, PathBuf};

use super::{MapOutcome, spaces_list, too_far};
use crate::geometry::Point;
use crate::names::UnknownName;
use crate::problem::diagnostic::Diagnostic;
use crate::problem::file::MapObject;
use crate::problem::validate::{Checker, root};
use crate::world::ros::{self, CellState, MapConvention, OccupancyGrid, UnknownCells};
use crate::world::{Map, MapSource, Obstacle, PolygonMap, SpaceId};

/// A ROS map's cells, kept during validation to name what blocks a point.
pub(in crate::problem::validate) struct GridCells {
    /// The map's YAML file as the problem names it.
    file: String,
    grid: OccupancyGrid,
    unknown: UnknownCells,
}

impl GridCells {
    fn blocks(&self, state: CellState) -> bool {
        match state {
            CellState::Free => false,
            CellState::Occupied => true,
            CellState::Unknown => self.unknown == UnknownCells::Blocked,
        }
    }

    fn describe(&self, state: CellState) -> String {
        let hint = if state == CellState::Unknown {
            " (\"unknown\": \"free\" would free unknown cells)"
        } else {
            ""
        };
        format!("{} cell of {}{hint}", state.word(), self.file)
    }

    /// Why a robot of `radius` cannot stand at `p` on this map, in words:
    /// the cell it is in, or the nearest blocked cell.
    pub(in crate::problem::validate) fn reason(&self, p: Point, radius: f64) -> String {
        let g = &self.grid;
        if let Some((column, row)) = g.cell_at(p) {
            let state = g.state(column, row);
            if self.blocks(state) {
                return format!("it is in an {}", self.describe(state));
            }
        }
        match self.nearest_blocked(p, radius + g.resolution) {
            Some((state, d)) if d < radius => format!(
                "it is within radius {radius} of an {} ({} m away)",
                self.describe(state),
                crate::problem::ranges::num((d * 1e6).round() / 1e6)
            ),
            Some((state, _)) => format!(
                "it is within half a cell of an {}, inside the outline of the blocked cells (simplified by up to half a cell)",
                self.describe(state)
            ),
            None => format!(
                "it is inside the outline of the blocked cells of {} (simplified by up to half a cell)",
                self.file
            ),
        }
    }

    /// The blocked cell nearest to `p` within `reach`, with its distance.
    fn nearest_blocked(&self, p: Point, reach: f64) -> Option<(CellState, f64)> {
        let g = &self.grid;
        let span = |v: f64, o: f64, n: usize| {
            let lo = ((v - reach - o) / g.resolution).floor().max(0.0) as usize;
            let hi = ((v + reach - o) / g.resolution).ceil().min(n as f64) as usize;
            lo..hi.max(lo)
        };
        let mut best: Option<(CellState, f64)> = None;
        for row in span(p.y, g.origin.y, g.height) {
            for column in span(p.x, g.origin.x, g.width) {
                let state = g.state(column, row);
                if !self.blocks(state) {
                    continue;
                }
                let r = g.cell_rect(column, row);
                let dx = (r.min.x - p.x).max(p.x - r.max.x).max(0.0);
                let dy = (r.min.y - p.y).max(p.y - r.max.y).max(0.0);
                let d = dx.hypot(dy);
                if d <= reach && best.is_none_or(|b| d < b.1) {
                    best = Some((state, d));
                }
            }
        }
        best
    }
}

/// How the problem gives a ROS map: `blocks`, `unknown` and `convention`
/// as written, and the YAML file's path.
struct RosOptions {
    blocks: Option<Vec<SpaceId>>,
    unknown: Option<UnknownCells>,
    convention: Option<MapConvention>,
    resolved: PathBuf,
}

/// Checks how a ROS map is referred to: alone in `map`, with sound
/// `blocks` and `unknown`, and existing.
fn ros_options(
    c: &mut Checker,
    o: &MapObject,
    file: &str,
    base: Option<&Path>,
) -> Option<RosOptions> {
    let path = root().key("map");
    let mut ok = true;
    if o.file.is_some()
        || o.format.is_some()
        || o.scale.is_some()
        || o.bounds.is_some()
        || !o.obstacles.is_empty()
        || !o.regions.is_empty()
    {
        c.error(
            Diagnostic::error(
                path.key("ros"),
                "a ROS map (\"ros\") cannot be combined with \"file\", \"format\", \"scale\", \"bounds\", \"obstacles\" or \"regions\"",
            )
            .help("keep \"ros\" (with \"blocks\" and \"unknown\" if wanted), or describe the map another way"),
        );
        ok = false;
    }
    let unknown = match o.unknown.as_deref().map(str::parse::<UnknownCells>) {
        None => None,
        Some(Ok(u)) => Some(u),
        Some(Err(UnknownName { given, known, .. })) => {
            c.error(
                Diagnostic::error(
                    path.key("unknown"),
                    format!("\"unknown\" is \"{given}\"; it must be {}", known.join(" or ")),
                )
                .help("\"blocked\" (the default) keeps robots out of unknown cells, \"free\" lets them in"),
            );
            ok = false;
            None
        }
    };
    let convention = match o.convention.as_deref().map(str::parse::<MapConvention>) {
        None => None,
        Some(Ok(v)) => Some(v),
        Some(Err(UnknownName { given, known, .. })) => {
            c.error(
                Diagnostic::error(
                    path.key("convention"),
                    format!("\"convention\" is \"{given}\"; it must be {}", known.join(" or ")),
                )
                .help("\"map_server\" (the default) reads the map as Nav2 does, \"grstapse\" as grstapse does (see docs/maps.md)"),
            );
            ok = false;
            None
        }
    };
    let blocks = match &o.blocks {
        None => None,
        Some(names) => {
            let ids = spaces_list(c, names, path.key("blocks"), "the ROS map", "blocks");
            ok &= ids.is_some();
            ids
        }
    };
    let resolved = base.map_or_else(|| Path::new(file).to_path_buf(), |b| b.join(file));
    if !resolved.is_file() {
        c.error(
            Diagnostic::error(
                path.key("ros"),
                format!("map file {} does not exist", resolved.display()),
            )
            .help("paths are relative to the problem file's folder; give the map's YAML file"),
        );
        ok = false;
    }
    ok.then_some(RosOptions {
        blocks,
        unknown,
        convention,
        resolved,
    })
}

/// A ROS map: read, and its blocked cells as obstacles of the spaces they
/// block (`blocks`, default every space).
pub(in crate::problem::validate) fn ros_map(
    c: &mut Checker,
    o: &MapObject,
    file: &str,
    base: Option<&Path>,
) -> MapOutcome {
    let path = root().key("map");
    let Some(RosOptions {
        blocks,
        unknown,
        convention,
        resolved,
    }) = ros_options(c, o, file, base)
    else {
        return MapOutcome::default();
    };
    let grid = match ros::load_as(&resolved, convention.unwrap_or_default()) {
        Ok(grid) => grid,
        Err(e) => {
            c.error(
                Diagnostic::error(path.key("ros"), format!("cannot load the map: {e}"))
                    .help("fix the map's YAML file or image (see docs/maps.md)"),
            );
            return MapOutcome::default();
        }
    };
    let extent = grid.extent();
    if let Some(why) = too_far(extent.min).or_else(|| too_far(extent.max)) {
        c.error(
            Diagnostic::error(path.key("ros"), format!("the map's extent: {why}"))
                .help("move the map's origin nearer to (0, 0)"),
        );
        return MapOutcome::default();
    }
    let unknown_cells = unknown.unwrap_or_default();
    let blocking: Vec<SpaceId> = blocks
        .clone()
        .unwrap_or_else(|| (0..c.spaces.len()).map(SpaceId::from).collect());
    let geometry = PolygonMap {
        bounds: extent,
        obstacles: grid
            .obstacles(unknown_cells, true)
            .into_iter()
            .enumerate()
            .map(|(k, polygon)| Obstacle {
                name: Some(format!("blocked cells {k} of {file}")),
                polygon,
                blocks: blocking.clone(),
            })
            .collect(),
        regions: Vec::new(),
    };
    let map = Map::File {
        file: file.to_string(),
        path: resolved,
        source: MapSource::Ros {
            blocks,
            unknown,
            convention,
        },
        geometry: geometry.clone(),
    };
    MapOutcome {
        grid: Some(GridCells {
            file: file.to_string(),
            grid,
            unknown: unknown_cells,
        }),
        ..MapOutcome::sound(map, geometry, Vec::new())
    }
}
