# Figure 15 of the fragsim study report: fig15_energy_split
# Written by fragsim's report generator. Re-plot with: gnuplot fig15_energy_split.gp
# (run in this folder; writes fig15_energy_split.svg and fig15_energy_split.png)
# Data: data/fig15_energy_split.csv (columns: 1=R 2=eta 3=E_R 4=E_R_se 5=K_trans 6=K_trans_se 7=K_rot 8=K_rot_se 9=K_internal 10=K_internal_se 11=U_stored 12=U_stored_se 13=E_diss 14=E_diss_se 15=ledger_error)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/fig15_energy_split.csv" using 2:3:4:1 with table if (abs($1 - (15)) <= 1e-9 * abs(15) + 1e-300)
set table $d2
plot "data/fig15_energy_split.csv" using 2:5:6:1 with table if (abs($1 - (15)) <= 1e-9 * abs(15) + 1e-300)
set table $d3
plot "data/fig15_energy_split.csv" using 2:7:8:1 with table if (abs($1 - (15)) <= 1e-9 * abs(15) + 1e-300)
set table $d4
plot "data/fig15_energy_split.csv" using 2:9:10:1 with table if (abs($1 - (15)) <= 1e-9 * abs(15) + 1e-300)
set table $d5
plot "data/fig15_energy_split.csv" using 2:11:12:1 with table if (abs($1 - (15)) <= 1e-9 * abs(15) + 1e-300)
set table $d6
plot "data/fig15_energy_split.csv" using 2:13:14:1 with table if (abs($1 - (15)) <= 1e-9 * abs(15) + 1e-300)
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
set object 1 rect from 0.7061107959888997, graph 0 to 0.81215588273199191, graph 1 behind fillcolor rgb "#f4a582" fillstyle solid 0.30 noborder
set arrow 1 from 0.7591333393604458, graph 0 to 0.7591333393604458, graph 1 nohead dt 2 lw 1.5 lc rgb "#b2182b" front
set xlabel "η"
set ylabel "fraction of E_0"
set key outside bottom center horizontal maxcols 3
set autoscale xfix
set offsets graph 0.03, graph 0.03, graph 0.3, 0
set yrange [0:*]
set title "Where E_0 went"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "fig15_energy_split.svg"
plot \
  $d1 using 1:2:3 with yerrorlines lw 2 pt 7 ps 0.8 lc rgb "#440154" title "E_R (breaking)", \
  $d2 using 1:2:3 with yerrorlines lw 2 pt 5 ps 0.8 lc rgb "#3e3879" title "fragment translation", \
  $d3 using 1:2:3 with yerrorlines lw 2 pt 9 ps 0.8 lc rgb "#32698b" title "fragment rotation", \
  $d4 using 1:2:3 with yerrorlines lw 2 pt 11 ps 0.8 lc rgb "#23938a" title "internal vibration", \
  $d5 using 1:2:3 with yerrorlines lw 2 pt 13 ps 0.8 lc rgb "#4db96e" title "stored elastic", \
  $d6 using 1:2:3 with yerrorlines lw 2 pt 7 ps 0.8 lc rgb "#7cd14f" title "dissipated", \
  NaN with lines dt 2 lw 1.5 lc rgb "#b2182b" title "η_c = 0.759 ± 0.053 (band: ± error)"
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "fig15_energy_split.png"
replot
set output
