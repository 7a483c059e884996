# The simulated scheduler at 2 to 1024 ranks (docs/CLUSTER.md): makespan and efficiency.
# Data: scripts/simulate_cluster.py --data (ranks makespan efficiency rank0_utilisation).
# gnuplot docs/results/cluster/cluster.gp  (from the repository's root) -> cluster.png
set terminal pngcairo size 1100,460 font ",11"
set output "docs/results/cluster/cluster.png"
set multiplot layout 1,2
set logscale xy
set grid
set xlabel "ranks (one writes the store)"
set ylabel "makespan (s)"
set key top right
d = "docs/results/cluster/"
plot d."sizes.dat" u 1:2 w lp pt 7 t "sizes (331 events, stored walls)", \
     d."sizes_x10.dat" u 1:2 w lp pt 5 t "sizes x 10 seeds", \
     d."quick_x100.dat" u 1:2 w lp pt 9 t "quick x 100 seeds, per-event transactions", \
     d."quick_x100_batched.dat" u 1:2 w lp pt 11 dt 2 t "quick x 100 seeds, batched inserts"
unset logscale y
set yrange [0:105]
set ylabel "efficiency (%) / rank 0 busy (%)"
set key at graph 0.02, graph 0.62 left
plot d."sizes.dat" u 1:($3*100) w lp pt 7 t "sizes: efficiency", \
     d."sizes_x10.dat" u 1:($3*100) w lp pt 5 t "sizes x 10: efficiency", \
     d."quick_x100.dat" u 1:($3*100) w lp pt 9 t "quick x 100: efficiency", \
     d."quick_x100.dat" u 1:($4*100) w lp pt 9 dt 3 t "quick x 100: rank 0 busy", \
     d."quick_x100_batched.dat" u 1:($3*100) w lp pt 11 dt 2 t "quick x 100 batched: efficiency"
unset multiplot
