# Error against time for one scene, with the Pareto fronts: gnuplot -c plot_pareto.gp DAT PNG
# SCENE "SIZES" THREADS. DAT (written by ssao_report sweep) holds, per size k of n: block k =
# all configurations, block n + k = the front against the converged SSAO, block 2n + k = the
# front against ray-traced AO; columns: ao_ms conv_rmse rt_rmse samples blur(0 none, 1 box, 2 depth).
dat = ARG1
scene = ARG3
sizes = ARG4
n = words(sizes)
set terminal pngcairo size 1200,480 font "DejaVu Sans,10"
set output ARG2
set multiplot layout 1,2 title sprintf("%s: error against SSAO + blur time (%s threads; labels = samples)", scene, ARG5)
set logscale xy
set grid
set xlabel "SSAO + blur, ms (median)"
set key top right
blurname(b) = b == 0 ? "none" : (b == 1 ? "box" : "depth")
pt(b) = b == 0 ? 6 : (b == 1 ? 4 : 8)
do for [panel = 0:1] {
    col = panel == 0 ? 2 : 3
    set ylabel (panel == 0 ? "RMSE against converged SSAO (grain)" : "RMSE against ray-traced AO (accuracy)")
    set title (panel == 0 ? "grain" : "accuracy")
    plot for [k = 0:n-1] for [b = 0:2] dat index k using ($5 == b ? $1 : 1/0):col \
             with points pt pt(b) ps 1.3 lc k+1 title sprintf("%s %s", word(sizes, k+1), blurname(b)), \
         for [k = 0:n-1] dat index (n * (panel + 1) + k) using 1:col with lines lw 2 lc k+1 dt 2 \
             title sprintf("%s front", word(sizes, k+1)), \
         for [k = 0:n-1] dat index k using 1:col:(sprintf("%d", $4)) with labels offset 0.9,0.5 \
             font ",7" tc lt k+1 notitle
}
unset multiplot
