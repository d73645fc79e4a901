"""Unit conversions for the edges, where people read feet, knots and nautical miles. Inside,
everything is SI (REP-103); these are the only definitions of the factors."""

FT_TO_M = 0.3048
KT_TO_MPS = 1852.0 / 3600.0
NM_TO_M = 1852.0
HOUR_S = 3600.0
