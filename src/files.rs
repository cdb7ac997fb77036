//! The error of the file layer: everything the CLI, the plots, the packager and the reports
//! read or write. Each names the file and says what went wrong there.

use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum FileError {
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: {source}", path.display())]
    Csv { path: PathBuf, source: csv::Error },
    #[error("{}: cannot draw the plot: {message}", path.display())]
    Plot { path: PathBuf, message: String },
    #[error("{}: cannot write the FMU archive: {source}", path.display())]
    Zip {
        path: PathBuf,
        source: zip::result::ZipError,
    },
    /// The content is not what it must be (the message says where and what).
    #[error("{0}")]
    Content(String),
}

impl FileError {
    pub fn io(path: &Path) -> impl FnOnce(std::io::Error) -> FileError + '_ {
        move |source| FileError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    pub fn csv(path: &Path) -> impl FnOnce(csv::Error) -> FileError + '_ {
        move |source| FileError::Csv {
            path: path.to_path_buf(),
            source,
        }
    }

    pub fn plot<E: std::fmt::Display>(path: &Path) -> impl FnOnce(E) -> FileError + '_ {
        move |e| FileError::Plot {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}

/// Creates the folder `path` (and its parents).
pub fn create_dir(path: &Path) -> Result<(), FileError> {
    std::fs::create_dir_all(path).map_err(FileError::io(path))
}
