//! Decoding `fmuResourceLocation` (FMI 2.0.4 section 2.1.6: a URI, RFC 3986, of the
//! `resources` folder of the unzipped FMU).

use std::path::PathBuf;

/// Why a resource location gives no folder.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LocationError {
    /// Not a URI at all.
    #[error("fmuResourceLocation \"{uri}\" is not a URI ({reason})")]
    NotAUri {
        /// The location as given.
        uri: String,
        /// The parser's message.
        reason: String,
    },
    /// A URI of another scheme than `file`.
    #[error("fmuResourceLocation \"{uri}\" is not a file: URI (scheme \"{scheme}\")")]
    NotFile {
        /// The location as given.
        uri: String,
        /// Its scheme.
        scheme: String,
    },
    /// A `file:` URI that names no local path (e.g. a remote host).
    #[error("fmuResourceLocation \"{uri}\" names no local path (host \"{host}\")")]
    NotLocal {
        /// The location as given.
        uri: String,
        /// Its host.
        host: String,
    },
}

/// The folder named by a `file:` URI in any of the forms hosts use: `file:///a/b`, `file:/a/b`,
/// `file://localhost/a/b`, percent-encoded, with or without a trailing slash.
pub fn resource_dir(uri: &str) -> Result<PathBuf, LocationError> {
    let url = url::Url::parse(uri).map_err(|e| LocationError::NotAUri {
        uri: uri.to_string(),
        reason: e.to_string(),
    })?;
    if url.scheme() != "file" {
        return Err(LocationError::NotFile {
            uri: uri.to_string(),
            scheme: url.scheme().to_string(),
        });
    }
    url.to_file_path().map_err(|()| LocationError::NotLocal {
        uri: uri.to_string(),
        host: url.host_str().unwrap_or("").to_string(),
    })
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn every_file_uri_form() {
        for uri in [
            "file:///tmp/my%20fmu/resources",
            "file:///tmp/my%20fmu/resources/",
            "file:/tmp/my%20fmu/resources",
            "file://localhost/tmp/my%20fmu/resources/",
            "file:///tmp/my fmu/resources",
        ] {
            let p = resource_dir(uri).unwrap_or_else(|e| panic!("{uri}: {e}"));
            assert_eq!(p, Path::new("/tmp/my fmu/resources"), "{uri}");
        }
    }

    #[test]
    fn other_locations_are_errors() {
        assert!(matches!(
            resource_dir("http://x/y"),
            Err(LocationError::NotFile { .. })
        ));
        assert!(matches!(
            resource_dir("/tmp/x"),
            Err(LocationError::NotAUri { .. })
        ));
        assert!(matches!(
            resource_dir("file://elsewhere/x"),
            Err(LocationError::NotLocal { .. })
        ));
    }
}
