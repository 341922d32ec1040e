"""Row following for an orchard tractor: AR(k) noise filter and steering."""
