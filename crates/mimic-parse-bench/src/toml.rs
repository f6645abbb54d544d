//! A generated TOML document: the yardstick input for taplo's parser.
//!
//! A realistic configuration mix, one service after the other, each with a
//! comment block, a table of scalar keys (basic and literal strings with
//! escapes, integers in decimal, hexadecimal and with separators, floats,
//! booleans, an offset date-time), inline arrays, an inline table, a
//! sub-table with a multi-line array and trailing comments, and an array of
//! tables. Every document is valid TOML.

use std::fmt::Write;

/// A valid TOML document of at least `size` bytes (at most one service,
/// about 900 bytes, more).
pub fn document(size: usize) -> String {
    let mut text = String::with_capacity(size + 1024);
    text.push_str(
        "# Generated configuration: one table per service.\n\
         title = \"generated services\"\n\
         version = 3\n\n",
    );
    let mut n = 0usize;
    while text.len() < size {
        service(&mut text, n);
        n += 1;
    }
    text
}

/// Appends service `n`.
fn service(text: &mut String, n: usize) {
    // Writing into a String cannot fail.
    let _ = write!(
        text,
        r#"# Service {n}: serves the tenant "t{tenant}".
# Keep the replicas in step with the backends below.
[services.svc_{n}]
name = "service-{n}"
description = "Handles \"requests\" for tenant {tenant}\tand logs them"
enabled = {enabled}
replicas = {replicas}
port = {port}
weight = {weight}.25
memory_limit = 1_073_741_824
mask = 0xff_{mask:02x}
created = 2024-05-{day:02}T07:32:00Z
path = 'C:\data\svc_{n}'
tags = ["web", "api", "tier-{tier}"]
ports = [8001, 8002, {port}]
limits = {{ cpu = 0.5, memory = "512Mi", burst = false }}

[services.svc_{n}.health]
# Probe settings of the service.
interval = 10  # seconds
timeout = 2.5
endpoints = [
  "/healthz",  # liveness
  "/readyz",
]

[[services.svc_{n}.backends]]
host = "10.0.{octet}.1"
port = 9000
ratio = -1.5e-3

[[services.svc_{n}.backends]]
host = "10.0.{octet}.2"
port = 9001
ratio = 2.0

"#,
        tenant = n % 97,
        enabled = !n.is_multiple_of(3),
        replicas = n % 5 + 1,
        port = 8000 + n % 1000,
        weight = n % 10,
        mask = n % 256,
        day = n % 28 + 1,
        tier = n % 3,
        octet = n % 256,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_document_reaches_the_size_and_grows_by_services() {
        let small = document(100);
        assert!(small.len() >= 100);
        assert_eq!(small.matches("[[services.svc_0.backends]]").count(), 2);
        let large = document(100_000);
        assert!(large.len() >= 100_000 && large.len() < 101_000);
        let services = large.matches("\n[services.svc_").count();
        assert!(services > 100, "{services} services");
    }

    #[test]
    fn services_differ() {
        let text = document(3_000);
        assert!(text.contains("name = \"service-0\""));
        assert!(text.contains("name = \"service-1\""));
        assert!(text.contains("created = 2024-05-02T07:32:00Z"));
    }
}
