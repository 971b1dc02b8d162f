# awk -F, -f csv_close.awk A.csv B.csv: exit 0 when B has A's rows and columns and every field
# equal as text, or as a number within 1e-6 of its column's largest magnitude in A (a build at
# another optimisation level rounds a virtual test's last digits differently, and a time of 0
# summed from steps comes out as 1e-20: experiment_round_trip.cmake).
NR == FNR {
  line[FNR] = $0; n = FNR
  for (i = 1; i <= NF; i++) { v = $i + 0; if (v < 0) v = -v; if (v > top[i]) top[i] = v }
  next
}
{
  m = FNR
  k = split(line[FNR], x, ",")
  if (k != NF) exit 1
  for (i = 1; i <= NF; i++) {
    if (x[i] == $i) continue
    d = x[i] - $i; if (d < 0) d = -d
    if (d > 1e-6 * top[i] + 1e-15) exit 1
  }
}
END { if (m != n) exit 1 }
