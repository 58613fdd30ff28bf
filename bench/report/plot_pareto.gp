# Error against time for one scene, both AO methods with their Pareto fronts:
#   gnuplot -c plot_pareto.gp DAT PNG SCENE "SIZES" THREADS "METHODS" "BLURS1" "BLURS2"
# METHODS names the methods in DAT ("seed horizon", or one of them); BLURSm lists the blur codes
# method m has (0 none, 1 box, 2 depth, 3 plane). DAT (written by ssao_report sweep) holds, for
# method m (from 0) and size k of n, block 3nm + k = all configurations, 3nm + n + k = the front
# against the method's converged estimate, 3nm + 2n + k = the front against ray-traced AO;
# columns: ao_ms conv_rmse rt_rmse label blur.
dat = ARG1
scene = ARG3
sizes = ARG4
methods = ARG6
n = words(sizes)
nm = words(methods)
blurs(m) = m == 1 ? ARG7 : ARG8
set terminal pngcairo size 1400,640 font "DejaVu Sans,10"
set output ARG2
set multiplot layout 1,2 title sprintf("%s: error against SSAO + blur time (%s threads; labels: seed = samples, horizon = slices x steps)", scene, ARG5)
set logscale xy
set grid xtics ytics mxtics mytics
set autoscale fix
set offsets graph 0.04, graph 0.04, graph 0.06, graph 0.06
set xtics (1, 2, 3, 5, 10, 20, 30, 50, 100, 200, 300, 500, 1000, 2000, 3000, 5000, 10000, 20000)
set ytics (0.0003, 0.0005, 0.001, 0.002, 0.003, 0.005, 0.01, 0.02, 0.03, 0.05, 0.1, 0.2, 0.3, 0.5)
set format xy "%g"
set xlabel "SSAO + blur, ms (median)"
set key below horizontal maxcols 4 font ",9"
blurname(b) = b == 0 ? "no blur" : (b == 1 ? "box" : (b == 2 ? "depth" : "plane"))
horizon(m) = word(methods, m) eq "horizon"
# Shape by blur (circle, square, triangle, diamond); the seed's open, the horizon's filled.
pt(b, m) = (b == 0 ? 6 : (b == 1 ? 4 : (b == 2 ? 8 : 12))) + (horizon(m) ? 1 : 0)
# Colour by method (seed blue, horizon red), lighter for the first size; the first size's front
# dashed.
colour(m, k) = word(horizon(m) ? "#f28e2b #b2182b #fdae6b #67000d" : "#4a90d9 #08306b #9ecae1 #08519c", (k - 1) % 4 + 1)
dash(k) = k == 1 ? 2 : 1
block(m, k, which) = 3 * n * (m - 1) + n * which + k - 1
do for [panel = 0:1] {
    col = panel == 0 ? 2 : 3
    set ylabel (panel == 0 ? "RMSE against the method's converged estimate (grain)" : "RMSE against ray-traced AO (accuracy)")
    set title (panel == 0 ? "grain (within each method)" : "accuracy (same reference for both)")
    plot for [m = 1:nm] for [k = 1:n] for [b in blurs(m)] dat index block(m, k, 0) \
             using ($5 == b + 0 ? $1 : 1/0):col with points pt pt(b + 0, m) ps 1.3 \
             lc rgb colour(m, k) title sprintf("%s %s %s", word(methods, m), word(sizes, k), blurname(b + 0)), \
         for [m = 1:nm] for [k = 1:n] dat index block(m, k, panel + 1) using 1:col with lines \
             lw 2 dt dash(k) lc rgb colour(m, k) title sprintf("%s front %s", word(methods, m), word(sizes, k)), \
         for [m = 1:nm] for [k = 1:n] dat index block(m, k, 0) using 1:col:(stringcolumn(4)) \
             with labels offset (horizon(m) ? -1.4 : 0.9), 0.6 font ",7" tc rgb colour(m, k) notitle
}
unset multiplot
