//! Freeing big results on another thread. An edit replaces the resolved
//! program of a long file (100,000 entries, each holding shared
//! strings) and its old syntax tree; freeing them takes a few
//! milliseconds that the next keystroke would otherwise wait for. They
//! are sent to one thread that drops what it receives.

use std::sync::OnceLock;
use std::sync::mpsc::{Sender, channel};

type Garbage = Box<dyn Send>;

fn dropper() -> Option<&'static Sender<Garbage>> {
    static DROPPER: OnceLock<Option<Sender<Garbage>>> = OnceLock::new();
    DROPPER
        .get_or_init(|| {
            let (sender, receiver) = channel::<Garbage>();
            std::thread::Builder::new()
                .name("mimic-drop".into())
                .spawn(move || receiver.into_iter().for_each(drop))
                .ok()
                .map(|_| sender)
        })
        .as_ref()
}

/// Drops `value` on the dropping thread (here, if it could not start).
pub(crate) fn drop_later<T: Send + 'static>(value: T) {
    if let Some(sender) = dropper() {
        // A send fails only if the thread is gone: then the value comes
        // back and is dropped here.
        let _ = sender.send(Box::new(value));
    }
}

/// A value that is dropped on the dropping thread.
#[derive(Debug)]
pub(crate) struct DroppedLater<T: Send + 'static>(Option<T>);

impl<T: Send + Default + 'static> Default for DroppedLater<T> {
    fn default() -> DroppedLater<T> {
        DroppedLater::new(T::default())
    }
}

impl<T: Send + 'static> DroppedLater<T> {
    /// Wraps `value`.
    pub(crate) fn new(value: T) -> DroppedLater<T> {
        DroppedLater(Some(value))
    }
}

impl<T: Send + 'static> std::ops::Deref for DroppedLater<T> {
    type Target = T;

    fn deref(&self) -> &T {
        self.0.as_ref().expect("taken only by drop")
    }
}

impl<T: Send + 'static> Drop for DroppedLater<T> {
    fn drop(&mut self) {
        if let Some(value) = self.0.take() {
            drop_later(value);
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    use super::DroppedLater;

    struct Flag(Arc<AtomicBool>, std::thread::ThreadId);

    impl Drop for Flag {
        fn drop(&mut self) {
            assert_ne!(std::thread::current().id(), self.1);
            self.0.store(true, Ordering::SeqCst);
        }
    }

    #[test]
    fn the_default_holds_a_value() {
        let value: DroppedLater<Vec<u8>> = DroppedLater::default();
        assert!(value.is_empty());
    }

    #[test]
    fn a_value_is_dropped_on_another_thread() {
        let dropped = Arc::new(AtomicBool::new(false));
        let value = DroppedLater::new(Flag(dropped.clone(), std::thread::current().id()));
        assert!(!value.0.as_ref().unwrap().0.load(Ordering::SeqCst));
        drop(value);
        let started = Instant::now();
        while !dropped.load(Ordering::SeqCst) {
            assert!(started.elapsed() < Duration::from_secs(10), "never dropped");
            std::thread::sleep(Duration::from_millis(1));
        }
    }
}
