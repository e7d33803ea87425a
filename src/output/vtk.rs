//! ParaView output: the points of a run as VTK PolyData files (`.vtp`, ASCII)
//! with velocity, pressure, phase and density, and a `.pvd` collection that
//! lists them with their simulated times.

use crate::core::math::{Real, DIM};
use crate::simulation::Simulation;
use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};

/// A time series of point files in one directory.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VtkSeries {
    /// Where the files go.
    pub directory: PathBuf,
    /// File name stem (the scene's name).
    pub stem: String,
    /// Simulated time between files, s (0: every time [`VtkSeries::due`] is asked).
    pub interval: Real,
    /// Files written so far: (time, file name).
    pub files: Vec<(Real, String)>,
}

impl VtkSeries {
    /// A series in `directory` (created if missing).
    pub fn new(directory: &Path, stem: &str, interval: Real) -> io::Result<VtkSeries> {
        std::fs::create_dir_all(directory)?;
        Ok(VtkSeries {
            directory: directory.to_path_buf(),
            stem: stem.to_string(),
            interval,
            files: Vec::new(),
        })
    }

    /// Whether a file is due at simulated time `time`.
    pub fn due(&self, time: Real) -> bool {
        match self.files.last() {
            None => true,
            Some(&(last, _)) => time >= last + self.interval * (1.0 - 1e-9) && time > last,
        }
    }

    /// Writes the points of `simulation` if a file is due at its time on a
    /// positive interval (with an interval of 0 the caller writes at its own
    /// output points).
    pub fn write_if_due(&mut self, simulation: &Simulation) -> io::Result<()> {
        if self.interval > 0.0 && self.due(simulation.time) {
            self.write(simulation)?;
        }
        Ok(())
    }

    /// Writes the points of `simulation` now and rewrites the collection file.
    /// Files of a later time (left by a run that was rolled back) are dropped
    /// from the collection.
    pub fn write(&mut self, simulation: &Simulation) -> io::Result<()> {
        let time = simulation.time;
        self.files.retain(|&(t, _)| t < time);
        let name = format!("{}_{:06}.vtp", self.stem, self.files.len());
        std::fs::write(self.directory.join(&name), poly_data(simulation))?;
        self.files.push((time, name));
        let mut pvd = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
        );
        for (t, file) in &self.files {
            writeln!(pvd, "    <DataSet timestep=\"{t:.9e}\" file=\"{file}\"/>").unwrap();
        }
        pvd.push_str("  </Collection>\n</VTKFile>\n");
        std::fs::write(self.directory.join(format!("{}.pvd", self.stem)), pvd)
    }
}

/// The points as one ASCII PolyData document.
fn poly_data(simulation: &Simulation) -> String {
    let cloud = &simulation.cloud;
    let n = cloud.len();
    let mut s = String::with_capacity(n * 120);
    writeln!(
        s,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\">"
    )
    .unwrap();
    s.push_str("      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for x in &cloud.position {
        let z = if DIM == 3 { x[DIM - 1] } else { 0.0 };
        writeln!(s, "{:.9e} {:.9e} {:.9e}", x[0], x[1], z).unwrap();
    }
    s.push_str("        </DataArray>\n      </Points>\n      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    s.push_str("        <DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for u in &cloud.velocity {
        let z = if DIM == 3 { u[DIM - 1] } else { 0.0 };
        writeln!(s, "{:.9e} {:.9e} {:.9e}", u[0], u[1], z).unwrap();
    }
    s.push_str("        </DataArray>\n        <DataArray type=\"Float64\" Name=\"pressure\" format=\"ascii\">\n");
    for p in &cloud.pressure {
        writeln!(s, "{p:.9e}").unwrap();
    }
    s.push_str("        </DataArray>\n        <DataArray type=\"Float64\" Name=\"density\" format=\"ascii\">\n");
    for d in &cloud.density {
        writeln!(s, "{d:.9e}").unwrap();
    }
    s.push_str("        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"phase\" format=\"ascii\">\n");
    for p in &cloud.phase {
        writeln!(s, "{p}").unwrap();
    }
    s.push_str("        </DataArray>\n      </PointData>\n      <Verts>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for i in 0..n {
        writeln!(s, "{i}").unwrap();
    }
    s.push_str("        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for i in 1..=n {
        writeln!(s, "{i}").unwrap();
    }
    s.push_str("        </DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    s
}
