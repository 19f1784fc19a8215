//! A panic while importing — in ashlight's code or in a library it calls on the file's
//! data — is a bug, but the user sees a refused file ([`SceneError::ImporterPanic`]), not a
//! crash. [`importing`] tells a process's panic hook that an import is under way, so that it
//! can stay quiet: the error reports the panic once, in one line.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::error::SceneError;

/// Imports under way in this process (any thread).
static IMPORTS: AtomicUsize = AtomicUsize::new(0);

/// Whether an import is under way in this process: a panic hook may leave the report of a
/// panic now to the import's error.
pub fn importing() -> bool {
    IMPORTS.load(Ordering::SeqCst) > 0
}

/// Runs `import` of `file`, turning a panic into [`SceneError::ImporterPanic`].
pub(crate) fn guarded<T>(
    file: &Path,
    import: impl FnOnce() -> Result<T, SceneError>,
) -> Result<T, SceneError> {
    IMPORTS.fetch_add(1, Ordering::SeqCst);
    // The import owns what it builds; nothing it touched is seen again after a panic.
    let result = catch_unwind(AssertUnwindSafe(import));
    IMPORTS.fetch_sub(1, Ordering::SeqCst);
    result.unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".into());
        Err(SceneError::ImporterPanic {
            file: file.into(),
            message,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_is_an_error_naming_the_file() {
        let hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let r: Result<(), _> = guarded(Path::new("x.gltf"), || panic!("boom"));
        std::panic::set_hook(hook);
        let e = r.unwrap_err();
        assert_eq!(e.kind(), "ImporterPanic");
        assert!(
            e.to_string().contains("x.gltf") && e.to_string().contains("boom"),
            "{e}"
        );
        assert!(!importing());
    }
}
