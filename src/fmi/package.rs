//! Packing a scene into an FMU archive: `modelDescription.xml` (generated),
//! `binaries/linux64/mpldd.so` (this crate's cdylib) and the scene file in
//! `resources/`. Deflate only; forward slashes.

use crate::fmi::instance::SCENE_FILE;
use crate::fmi::model_description::{model_description, MODEL_IDENTIFIER};
use crate::scene::Scene;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

/// The FMI platform folder of this build.
pub const PLATFORM: &str = if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
    "linux64"
} else if cfg!(all(target_os = "windows", target_pointer_width = "64")) {
    "win64"
} else if cfg!(target_os = "macos") {
    "darwin64"
} else {
    "unknown"
};

/// The shared-library file name of the binary inside the archive.
pub fn binary_name() -> String {
    format!(
        "{MODEL_IDENTIFIER}{}",
        if cfg!(target_os = "windows") {
            ".dll"
        } else if cfg!(target_os = "macos") {
            ".dylib"
        } else {
            ".so"
        }
    )
}

/// Where cargo puts the cdylib next to an executable of the same build.
pub fn default_library() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let dir = exe.parent()?;
    let name = if cfg!(target_os = "windows") {
        "mpldd.dll"
    } else if cfg!(target_os = "macos") {
        "libmpldd.dylib"
    } else {
        "libmpldd.so"
    };
    Some(dir.join(name))
}

/// Packs the scene file `scene_path` with the binary `library` into `output`.
/// Errors say which file or which scene field is at fault.
pub fn pack(scene_path: &Path, library: &Path, output: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(scene_path)
        .map_err(|e| format!("cannot read scene {}: {e}", scene_path.display()))?;
    let scene = Scene::from_toml(&text).map_err(|e| format!("{}: {e}", scene_path.display()))?;
    let xml = model_description(&scene, &text)?;
    let binary = std::fs::read(library).map_err(|e| {
        format!(
            "cannot read the FMU binary {}: {e} (build it with `cargo build --release`)",
            library.display()
        )
    })?;
    if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let file = std::fs::File::create(output)
        .map_err(|e| format!("cannot write {}: {e}", output.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/{PLATFORM}/{}", binary_name()), &binary),
        (format!("resources/{SCENE_FILE}"), text.as_bytes()),
    ];
    let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", output.display());
    for (name, bytes) in entries {
        let options = if name.starts_with("binaries/") {
            options.unix_permissions(0o755)
        } else {
            options
        };
        zip.start_file(name, options).map_err(|e| fail(&e))?;
        zip.write_all(bytes).map_err(|e| fail(&e))?;
    }
    zip.finish().map_err(|e| fail(&e))?;
    Ok(())
}
