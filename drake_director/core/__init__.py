"""The shared-autonomy core: object model, affordances and their sync, task
queues and the task library, task sequences, the plan lifecycle and the App
that wires them. Qt-free: it runs headless, in scripts and in tests."""
