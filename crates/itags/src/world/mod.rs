//! The world robots move in: the map model (bounds, obstacles, regions,
//! spaces) and every map file format it is read from: RoboCup Rescue GML
//! ([`robocup`]), ROS `map_server` occupancy grids ([`ros`]), and the
//! tracing of grid cells into polygons they share. Below the problem model,
//! which names a map and checks the rest of the problem against it.

mod outline;
pub mod robocup;
pub mod ros;

use std::path::PathBuf;

use crate::geometry::{Point, Rect, disc_hits_ring, ring_contains};

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(pub u32);

        impl $name {
            /// The id as an index into the problem's list.
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }

        impl From<usize> for $name {
            fn from(i: usize) -> $name {
                $name(i as u32)
            }
        }
    };
}

pub(crate) use id_type;

id_type!(
    /// A named space (`ground`, `air`, ...) that decides which obstacles apply.
    SpaceId
);

/// A polygon that robots of some spaces cannot enter (`map.obstacles[]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// Its name, for messages (optional).
    pub name: Option<String>,
    /// A simple polygon, as a ring of corners.
    pub polygon: Vec<Point>,
    /// The spaces it blocks (a building blocks `ground` but not `air`).
    pub blocks: Vec<SpaceId>,
}

/// A polygon robots of some spaces must stay inside (`map.regions[]`):
/// roads, say. A space with regions is confined to their union.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// Its name, for messages (optional).
    pub name: Option<String>,
    /// A simple polygon, as a ring of corners.
    pub polygon: Vec<Point>,
    /// The spaces it confines.
    pub spaces: Vec<SpaceId>,
}

/// Bounds, obstacles and regions given in the problem file.
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonMap {
    /// The box every robot stays inside.
    pub bounds: Rect,
    /// Polygons that block some spaces.
    pub obstacles: Vec<Obstacle>,
    /// Polygons that confine some spaces.
    pub regions: Vec<Region>,
}

/// Why a disc cannot stand at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Blocked {
    /// The disc leaves the map's bounds.
    OutsideBounds,
    /// The disc overlaps this obstacle (an index into `obstacles`).
    Obstacle(usize),
    /// The centre lies outside every region of the space.
    OutsideRegions,
}

impl PolygonMap {
    /// Whether a robot of radius `r` moving in `space` can stand at `p`.
    ///
    /// The disc must lie inside the bounds and clear of every obstacle that
    /// blocks the space; for regions only the centre is checked (a disc may
    /// straddle adjacent regions; the motion layer checks the union exactly).
    pub fn stand(&self, space: SpaceId, p: Point, r: f64) -> Result<(), Blocked> {
        self.stand_among(&self.boxes(), space, p, r)
    }

    /// The bounding boxes of the map's obstacles and regions, so that many
    /// [`PolygonMap::stand_among`] calls skip the polygons far away (a city
    /// has thousands; validation asks for every robot and task point).
    pub fn boxes(&self) -> MapBoxes {
        let of = |ring: &[Point]| Rect::around(ring.iter().copied()).unwrap_or(self.bounds);
        MapBoxes {
            obstacles: self.obstacles.iter().map(|o| of(&o.polygon)).collect(),
            regions: self.regions.iter().map(|g| of(&g.polygon)).collect(),
        }
    }

    /// [`PolygonMap::stand`], with this map's [`PolygonMap::boxes`].
    pub fn stand_among(
        &self,
        boxes: &MapBoxes,
        space: SpaceId,
        p: Point,
        r: f64,
    ) -> Result<(), Blocked> {
        if !self.bounds.contains_disc(p, r) {
            return Err(Blocked::OutsideBounds);
        }
        // A box grown by more than the radius (a metre more, far beyond
        // rounding) that misses the centre cannot hold a polygon the disc
        // touches.
        let near = |b: &Rect| b.expanded(r + 1.0).contains_disc(p, 0.0);
        if let Some(i) = self
            .obstacles
            .iter()
            .zip(&boxes.obstacles)
            .position(|(o, b)| {
                o.blocks.contains(&space) && near(b) && disc_hits_ring(&o.polygon, p, r)
            })
        {
            return Err(Blocked::Obstacle(i));
        }
        let mut regions = self
            .regions
            .iter()
            .zip(&boxes.regions)
            .filter(|(g, _)| g.spaces.contains(&space))
            .peekable();
        if regions.peek().is_some()
            && !regions.any(|(g, b)| near(b) && ring_contains(&g.polygon, p))
        {
            return Err(Blocked::OutsideRegions);
        }
        Ok(())
    }
}

/// The bounding boxes of a [`PolygonMap`]'s polygons, in its order.
#[derive(Clone, Debug, PartialEq)]
pub struct MapBoxes {
    obstacles: Vec<Rect>,
    regions: Vec<Rect>,
}

/// The supported formats of external map files (`map.format`).
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    strum::Display,
    strum::EnumIter,
    strum::EnumString,
    strum::IntoStaticStr,
)]
#[strum(parse_err_ty = crate::names::UnknownName, parse_err_fn = unknown_map_format)]
pub enum MapFileFormat {
    /// A RoboCup Rescue simulation map (GML), with its scenario beside it.
    #[strum(serialize = "robocup-gml")]
    RobocupGml,
}

fn unknown_map_format(s: &str) -> crate::names::UnknownName {
    crate::names::unknown::<MapFileFormat>("map format", s)
}

impl MapFileFormat {
    /// The name in files (`map.format`).
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// How a map file is read, as the problem gives it.
#[derive(Clone, Debug, PartialEq)]
pub enum MapSource {
    /// `{"file": ..., "format": "robocup-gml"}`: a RoboCup Rescue map.
    RobocupGml {
        /// `scale` as written (default 1).
        scale: Option<f64>,
    },
    /// `{"ros": ...}`: a ROS `map_server` occupancy grid (YAML and image).
    Ros {
        /// `blocks` as written: the spaces its blocked cells block (default
        /// every space).
        blocks: Option<Vec<SpaceId>>,
        /// `unknown` as written: whether unknown cells block (default
        /// blocked).
        unknown: Option<ros::UnknownCells>,
        /// `convention` as written: how the YAML file and image are read
        /// (default `map_server`'s way).
        convention: Option<ros::MapConvention>,
    },
}

/// The map robots move on (`map`).
#[derive(Clone, Debug, PartialEq)]
pub enum Map {
    /// No obstacles: every straight line is a path.
    Open,
    /// Bounds, obstacles and regions written in the problem file.
    Polygons(PolygonMap),
    /// A map in another file, loaded during validation.
    File {
        /// As written in the problem (`file`, or `ros`).
        file: String,
        /// Resolved against the problem file's folder.
        path: PathBuf,
        /// What kind of file it is, and how it is read.
        source: MapSource,
        /// What the file holds, as bounds, obstacles and regions.
        geometry: PolygonMap,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use std::path::Path;

    /// The boxes only skip polygons: on the RoboCup test city (buildings,
    /// and roads as regions), at random points and radii, `stand` agrees
    /// with a check of every polygon.
    #[test]
    fn standing_with_boxes_is_standing_against_every_polygon() {
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/maps/robocup-test/map.gml");
        let map = robocup::load(&path, 1.0).unwrap();
        let ground = SpaceId::from(0);
        let geometry = map.geometry(ground);
        let every = |p: Point, r: f64| -> Result<(), Blocked> {
            if !geometry.bounds.contains_disc(p, r) {
                return Err(Blocked::OutsideBounds);
            }
            if let Some(i) = geometry
                .obstacles
                .iter()
                .position(|o| o.blocks.contains(&ground) && disc_hits_ring(&o.polygon, p, r))
            {
                return Err(Blocked::Obstacle(i));
            }
            let regions: Vec<&Region> = (geometry.regions.iter())
                .filter(|g| g.spaces.contains(&ground))
                .collect();
            match regions.is_empty() || regions.iter().any(|g| ring_contains(&g.polygon, p)) {
                true => Ok(()),
                false => Err(Blocked::OutsideRegions),
            }
        };
        let b = geometry.bounds;
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(5);
        let mut outcomes = [0usize; 4];
        for _ in 0..3000 {
            let p = Point::new(
                rng.gen_range(b.min.x..b.max.x),
                rng.gen_range(b.min.y..b.max.y),
            );
            let r = [0.0, 0.5, 1.5, 4.0][rng.gen_range(0..4)];
            let got = geometry.stand(ground, p, r);
            assert_eq!(got, every(p, r), "at {p:?}, radius {r}");
            outcomes[match got {
                Ok(()) => 0,
                Err(Blocked::OutsideBounds) => 1,
                Err(Blocked::Obstacle(_)) => 2,
                Err(Blocked::OutsideRegions) => 3,
            }] += 1;
        }
        assert!(
            outcomes[0] > 50 && outcomes[2] > 50 && outcomes[3] > 50,
            "{outcomes:?}"
        );
    }
}
