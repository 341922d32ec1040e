# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Row following for an orchard tractor: AR(k) noise filter and steering."""
