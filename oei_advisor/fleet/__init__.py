"""A fleet's bags on a distributed engine (Dask): one task per bag, the per-sample path the
node's own (replay through the advisor core), a bag's failure that bag's result."""
