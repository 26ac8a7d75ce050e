//! ParaView fields (`bigend run --vtk`): the film on the bearing surface as
//! VTK XML structured grids (vtkio).
//!
//! The surface is the cylinder of the bearing radius `R`, points
//! `(R cos θ, R sin θ, z)` in the rod frame (x towards the small end), the
//! node columns closed by repeating the column at θ = 0 at 360°. Point data,
//! SI: `gap_m`, `pressure_pa`, `void_fraction`, `asperity_pressure_pa`, and
//! in the cycle averages `mean_pressure_pa`, `mean_asperity_pressure_pa`
//! and the damage maps.
//!
//! A cycle run writes `vtk/step_NNNN.vts` for every step of the last cycle,
//! `fields.pvd` (the time-series index ParaView opens as an animation, time
//! = crank angle in degrees) and `cycle_mean.vts`; a steady run writes
//! `fields.vts`. The `.pvd` collection is four lines of XML that vtkio does
//! not model, so it is written here.

use std::path::{Path, PathBuf};

use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataSet, Extent, Piece, StructuredGridPiece, Version, Vtk,
};

use crate::error::Error;

/// The film fields of one step, SI, one value per node (axial fastest).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Crank angle at the end of the step, degrees.
    pub crank_deg: f64,
    /// Gap the film sees, m.
    pub gap_m: Vec<f64>,
    /// Film pressure, Pa.
    pub pressure_pa: Vec<f64>,
    /// Void fraction.
    pub void_fraction: Vec<f64>,
    /// Asperity contact pressure, Pa.
    pub asperity_pressure_pa: Vec<f64>,
}

impl Frame {
    /// The frame's fields with their names.
    pub fn fields(&self) -> [(&'static str, &[f64]); 4] {
        [
            ("gap_m", &self.gap_m),
            ("pressure_pa", &self.pressure_pa),
            ("void_fraction", &self.void_fraction),
            ("asperity_pressure_pa", &self.asperity_pressure_pa),
        ]
    }
}

/// The bearing surface of radius `radius` (m) with node columns at
/// `theta_deg` and rows at `z_m`.
#[derive(Debug, Clone, Copy)]
pub struct Surface<'a> {
    /// Shell angle of each node column, degrees.
    pub theta_deg: &'a [f64],
    /// Axial position of each node row, m.
    pub z_m: &'a [f64],
    /// Bearing radius, m.
    pub radius: f64,
}

impl Surface<'_> {
    /// A structured grid of the surface with the point fields `fields`.
    fn grid(&self, title: &str, fields: &[(&str, &[f64])]) -> Vtk {
        let (n_t, n_z) = (self.theta_deg.len(), self.z_m.len());
        let mut points = Vec::with_capacity(3 * (n_t + 1) * n_z);
        for i in 0..=n_t {
            let theta = self.theta_deg[i % n_t].to_radians();
            for &z in self.z_m {
                points.extend([self.radius * theta.cos(), self.radius * theta.sin(), z]);
            }
        }
        let closed = |values: &[f64]| -> Vec<f64> {
            let mut v = values.to_vec();
            v.extend_from_slice(&values[..n_z]);
            v
        };
        let extent = Extent::Ranges([0..=(n_z as i32 - 1), 0..=(n_t as i32), 0..=0]);
        Vtk {
            version: Version::new((1, 0)),
            title: title.to_owned(),
            byte_order: ByteOrder::LittleEndian,
            file_path: None,
            data: DataSet::StructuredGrid {
                extent: extent.clone(),
                meta: None,
                pieces: vec![Piece::Inline(Box::new(StructuredGridPiece {
                    extent,
                    points: points.into(),
                    data: Attributes {
                        point: fields
                            .iter()
                            .map(|(name, values)| {
                                Attribute::scalars(*name, 1).with_data(closed(values))
                            })
                            .collect(),
                        cell: Vec::new(),
                    },
                }))],
            },
        }
    }

    /// Writes the grid with `fields` to `path` (atomically, [`crate::atomic`]).
    fn write(&self, path: &Path, title: &str, fields: &[(&str, &[f64])]) -> Result<(), Error> {
        let vtk = self.grid(title, fields);
        crate::atomic::replace(path, |tmp| {
            vtk.export(tmp)
                .map_err(|e| std::io::Error::other(e.to_string()))
        })
    }
}

/// Writes the steady film `frame` as `dir/fields.vts`.
///
/// # Errors
/// [`Error::Write`].
pub fn write_steady_vtk(dir: &Path, surface: Surface<'_>, frame: &Frame) -> Result<PathBuf, Error> {
    crate::report::create_dir(dir)?;
    let path = dir.join("fields.vts");
    surface.write(&path, "bigend steady film", &frame.fields())?;
    Ok(path)
}

/// Writes the frames of a cycle (`dir/vtk/step_NNNN.vts`, `dir/fields.pvd`)
/// and the cycle averages `means` (`dir/cycle_mean.vts`).
///
/// # Errors
/// [`Error::Write`].
pub fn write_cycle_vtk(
    dir: &Path,
    surface: Surface<'_>,
    frames: &[Frame],
    means: &[(&str, &[f64])],
) -> Result<Vec<PathBuf>, Error> {
    let steps = dir.join("vtk");
    crate::report::create_dir(&steps)?;
    let mut collection = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
    );
    for (k, frame) in frames.iter().enumerate() {
        let name = format!("step_{:04}.vts", k + 1);
        surface.write(
            &steps.join(&name),
            &format!("bigend film at crank angle {} deg", frame.crank_deg),
            &frame.fields(),
        )?;
        collection.push_str(&format!(
            "<DataSet timestep=\"{}\" part=\"0\" file=\"vtk/{name}\"/>\n",
            frame.crank_deg
        ));
    }
    collection.push_str("</Collection>\n</VTKFile>\n");
    let pvd = dir.join("fields.pvd");
    crate::atomic::write_bytes(&pvd, collection.as_bytes())?;
    let mean = dir.join("cycle_mean.vts");
    surface.write(&mean, "bigend cycle averages", means)?;
    Ok(vec![pvd, mean, steps])
}
