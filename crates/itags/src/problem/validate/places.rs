//! Places, and the points that refer to them: a point in the file is either
//! coordinates or the name of a place.

use super::map::check_point;
use super::names::Names;
use super::{Checker, item_name, root};
use crate::geometry::{Point, Rect};
use crate::problem::diagnostic::JsonPath;
use crate::problem::file::{PointSpec, ProblemFile};
use crate::problem::{Place, PlaceId, Site};

/// The checked places, and what resolves a point of the file to a [`Site`].
pub(super) struct Sites<'a> {
    /// The map's bounds, when it has sound ones.
    bounds: Option<Rect>,
    names: Names<'a>,
    /// The sound places, in order.
    pub(super) places: Vec<Place>,
    /// Whether every place is sound; a point naming a place resolves only
    /// then, since the indices of `places` are the place ids.
    complete: bool,
}

/// The places of the map file that the problem does not redefine.
pub(super) fn map_places_kept(
    file: &ProblemFile,
    map_places: Vec<(String, Point)>,
) -> Vec<(String, Point)> {
    map_places
        .into_iter()
        .filter(|(n, _)| !file.places.0.iter().any(|(m, _)| m == n))
        .collect()
}

/// Checks the problem's own places, then `map_places` (those of the map
/// file it does not redefine): names, and points against `bounds`.
pub(super) fn places<'f: 'p, 'p>(
    c: &mut Checker<'f>,
    map_places: &'p [(String, Point)],
    bounds: Option<Rect>,
) -> Sites<'p> {
    let file: &'f ProblemFile = c.file;
    let all_places: Vec<(JsonPath, &str, Point, bool)> = file
        .places
        .0
        .iter()
        .enumerate()
        .map(|(i, (n, p))| (root().key("places").member(i, n), n.as_str(), *p, false))
        .chain(
            map_places
                .iter()
                .map(|(n, p)| (root().key("map").key("file"), n.as_str(), *p, true)),
        )
        .collect();
    let place_names = Names::build(
        "place",
        all_places.iter().map(|(path, n, _, _)| (path.clone(), *n)),
        &mut c.diags,
    );
    let mut places = Vec::new();
    for (i, (path, name, p, from_map)) in all_places.iter().enumerate() {
        let item = item_name("place", name);
        if check_point(c, *p, bounds, path, &item) && place_names.get(name) == Some(i) {
            let point = c.point_id(*p);
            places.push(Place {
                name: name.to_string(),
                point,
                from_map: *from_map,
            });
        }
    }
    let place_ok = places.len() == all_places.len();
    Sites {
        bounds,
        names: place_names,
        places,
        complete: place_ok,
    }
}

impl Sites<'_> {
    /// Resolves a point of the file: coordinates are checked against the
    /// map's bounds, a place name against the places.
    pub(super) fn resolve(
        &self,
        c: &mut Checker,
        spec: &PointSpec,
        path: JsonPath,
        item: &str,
    ) -> Option<Site> {
        match spec {
            PointSpec::At(p) => check_point(c, *p, self.bounds, &path, item).then(|| Site {
                point: c.point_id(*p),
                place: None,
            }),
            PointSpec::Place(name) => {
                let i = self.names.resolve(name, &path, item, &mut c.diags)?;
                if !self.complete {
                    return None;
                }
                Some(Site {
                    point: self.places[i].point,
                    place: Some(PlaceId::from(i)),
                })
            }
        }
    }
}
