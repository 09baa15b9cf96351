"""The race's lap task (issue 26): steering and throttle/brake round a circuit, against the QSS limit."""
