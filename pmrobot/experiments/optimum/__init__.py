"""The reference optimum: trajectory optimisation on the exact model (`solve`, CasADi and IPOPT) and every behaviour's gap to the shipped or given optimum (`gaps`)."""
