//! Built-in colour maps, shipped as `assets/colormaps/<name>.json` (256 sRGB entries each,
//! embedded in the binary and parsed on first use). The perceptually uniform maps (viridis,
//! magma, inferno, plasma) are matplotlib's `_cm_listed` tables by S. van der Walt and
//! N. Smith (2015, CC0); cividis is Nuñez, Anderton and Renslow (PLoS ONE 13(7), 2018); gray
//! is the linear ramp; coolwarm is K. Moreland's diverging map ("Diverging Color Maps for
//! Scientific Visualization", ISVC 2009) as matplotlib samples it. Each file names its source.
#![deny(unsafe_code)]
use super::{srgb_to_linear, ColorPoint};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Colormap {
    Viridis,
    Magma,
    Inferno,
    Plasma,
    Cividis,
    Gray,
    Coolwarm,
}

#[derive(Deserialize)]
struct MapFile {
    name: String,
    /// sRGB components 0..1.
    colors: Vec<[f32; 3]>,
}

impl Colormap {
    pub const ALL: [Colormap; 7] = [Colormap::Viridis, Colormap::Magma, Colormap::Inferno, Colormap::Plasma, Colormap::Cividis, Colormap::Gray, Colormap::Coolwarm];

    pub fn name(self) -> &'static str {
        match self {
            Colormap::Viridis => "viridis",
            Colormap::Magma => "magma",
            Colormap::Inferno => "inferno",
            Colormap::Plasma => "plasma",
            Colormap::Cividis => "cividis",
            Colormap::Gray => "gray",
            Colormap::Coolwarm => "coolwarm",
        }
    }

    /// By name (`grey` is accepted for `gray`).
    pub fn parse(s: &str) -> Result<Colormap, String> {
        let s = s.to_ascii_lowercase();
        let s = if s == "grey" { "gray".to_string() } else { s };
        Colormap::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| {
            format!("unknown colour map '{s}'; one of: {}", Colormap::ALL.map(|m| m.name()).join(", "))
        })
    }

    fn source(self) -> &'static str {
        match self {
            Colormap::Viridis => include_str!("../../../assets/colormaps/viridis.json"),
            Colormap::Magma => include_str!("../../../assets/colormaps/magma.json"),
            Colormap::Inferno => include_str!("../../../assets/colormaps/inferno.json"),
            Colormap::Plasma => include_str!("../../../assets/colormaps/plasma.json"),
            Colormap::Cividis => include_str!("../../../assets/colormaps/cividis.json"),
            Colormap::Gray => include_str!("../../../assets/colormaps/gray.json"),
            Colormap::Coolwarm => include_str!("../../../assets/colormaps/coolwarm.json"),
        }
    }

    /// The published sRGB entries (256, first = the map's low end).
    pub fn srgb(self) -> &'static [[f32; 3]] {
        static MAPS: OnceLock<Vec<Vec<[f32; 3]>>> = OnceLock::new();
        let maps = MAPS.get_or_init(|| {
            Colormap::ALL
                .iter()
                .map(|m| match serde_json::from_str::<MapFile>(m.source()) {
                    // The files are part of the build (include_str!); the unit test parses them all.
                    Ok(f) if f.name == m.name() && f.colors.len() >= 2 => f.colors,
                    _ => vec![[0.0; 3], [1.0; 3]],
                })
                .collect()
        });
        &maps[Colormap::ALL.iter().position(|m| *m == self).unwrap_or(0)]
    }

    /// The map as linear-RGB colour points evenly spread over `lo..hi`.
    pub fn color_points(self, lo: f32, hi: f32) -> Vec<ColorPoint> {
        let c = self.srgb();
        let n = c.len();
        c.iter()
            .enumerate()
            .map(|(i, s)| ColorPoint { value: lo + (hi - lo) * i as f32 / (n - 1) as f32, rgb: s.map(srgb_to_linear) })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_parse_and_endpoints_equal_the_published_values() {
        for m in Colormap::ALL {
            let f: MapFile = serde_json::from_str(m.source()).unwrap_or_else(|e| panic!("{}: {e}", m.name()));
            assert_eq!(f.name, m.name());
            assert_eq!(f.colors.len(), 256, "{}", m.name());
            assert_eq!(Colormap::parse(m.name()), Ok(m));
        }
        // matplotlib _cm_listed.py first / last rows; Moreland's coolwarm end points (as
        // matplotlib evaluates its segment data); gray is 0 .. 1.
        let published: [(Colormap, [f32; 3], [f32; 3]); 7] = [
            (Colormap::Viridis, [0.267004, 0.004874, 0.329415], [0.993248, 0.906157, 0.143936]),
            (Colormap::Magma, [0.001462, 0.000466, 0.013866], [0.987053, 0.991438, 0.749504]),
            (Colormap::Inferno, [0.001462, 0.000466, 0.013866], [0.988362, 0.998364, 0.644924]),
            (Colormap::Plasma, [0.050383, 0.029803, 0.527975], [0.940015, 0.975158, 0.131326]),
            (Colormap::Cividis, [0.0, 0.135112, 0.304751], [0.995737, 0.909344, 0.217772]),
            (Colormap::Gray, [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
            (Colormap::Coolwarm, [0.229806, 0.298718, 0.753683], [0.705673, 0.015556, 0.150233]),
        ];
        for (m, first, last) in published {
            let c = m.srgb();
            for k in 0..3 {
                assert!((c[0][k] - first[k]).abs() < 2e-6 && (c[255][k] - last[k]).abs() < 2e-6, "{}: {:?} .. {:?}", m.name(), c[0], c[255]);
            }
        }
        assert!(Colormap::parse("grey") == Ok(Colormap::Gray) && Colormap::parse("jet").unwrap_err().contains("viridis"));
    }

    #[test]
    fn colour_points_are_linear_and_spread_over_the_range() {
        let p = Colormap::Gray.color_points(0.2, 0.6);
        assert_eq!(p.len(), 256);
        assert!((p[0].value - 0.2).abs() < 1e-6 && (p[255].value - 0.6).abs() < 1e-6);
        // sRGB 0.5 (entry ~127.5) is linear ~0.214.
        let mid = p[128].rgb[0];
        assert!((mid - srgb_to_linear(128.0 / 255.0)).abs() < 1e-3, "{mid}");
    }
}
