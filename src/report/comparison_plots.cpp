#include <filesystem>
#include <sstream>

#include "tractionlab/report/comparison.hpp"
#include "tractionlab/report/gnuplot.hpp"

namespace fs = std::filesystem;

namespace tl::report {

std::vector<std::string> write_comparison_plots(const std::string& dir, const std::vector<ComparedRun>& runs) {
  const fs::path d(dir);
  const Scenario& sc = *runs.front().sc;
  fs::create_directories(d / "plots");
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  // Every file name and label through gp_quote: a folder or scenario name is data, never gnuplot syntax.
  auto csv = [&](std::size_t i) { return gp_quote((d / runs[i].subdir / "timeseries.csv").string()); };
  auto title = [](const std::string& t) { return " t " + gp_quote(t); };
  auto lc = [&](std::size_t i) { return std::string(" lc rgb '") + colours[i % 6] + "'"; };
  struct Fig {
    std::string file, title, ylabel, plot;
  };
  std::vector<Fig> figs;
  const bool car = sc.car();
  const int n_wheels = car ? 4 : 1;
  const char* wheel_names[] = {"front-left", "front-right", "rear-left", "rear-right"};
  for (int w = 0; w < n_wheels; ++w) {
    const std::string W = "w" + std::to_string(w) + "_";
    const std::string suffix = car ? "_" + W.substr(0, W.size() - 1) : "";
    const std::string which = car ? std::string(", wheel ") + std::to_string(w) + " (" + wheel_names[w] + ")" : "";
    std::string p;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (i) p += ", ";
      p += csv(i) + " u 't':'v' w l lw 2" + lc(i) + title("v, " + runs[i].label) + ", " + csv(i) + " u 't':'" + W +
           "speed' w l lw 2 dt 2" + lc(i) + title("r w, " + runs[i].label);
    }
    figs.push_back({"speeds" + suffix + ".png", "Vehicle speed v and wheel speed r w (paper Fig. 2, 3)" + which, "speed [m/s]", p});
    p.clear();
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (i) p += ", ";
      p += csv(i) + " u 't':'" + W + "slip' w l lw 2" + lc(i) + title("slip, " + runs[i].label);
    }
    p += ", " + csv(0) + " u 't':(column('" + W + "active') > 0 ? column('" + W + "slip_ref') : NaN) w l lw 2 dt 2 lc rgb '#000000'" + title("slip_ref, " + runs[0].label);
    figs.push_back({"slip" + suffix + ".png", "Slip against slip_ref (paper Fig. 4)" + which, "slip [1]", p});
    p = csv(0) + " u 't':'" + W + "brake_demand' w l lw 2 dt 2 lc rgb '#555555' t 'driver demand'";
    for (std::size_t i = 0; i < runs.size(); ++i) p += ", " + csv(i) + " u 't':'" + W + "brake_torque' w l lw 2" + lc(i) + title("applied, " + runs[i].label);
    figs.push_back({"brake_torque" + suffix + ".png", "Brake torque (paper Fig. 1)" + which, "torque [N m]", p});
    p.clear();
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (i) p += ", ";
      p += csv(i) + " u 't':'" + W + "control' w l lw 2" + lc(i) + title("u, " + runs[i].label) + ", " + csv(i) + " u 't':'" + W +
           "torque' w l lw 1 dt 3" + lc(i) + title("T on the wheel, " + runs[i].label);
    }
    figs.push_back({"control" + suffix + ".png", "Control signal u and wheel torque T (paper Fig. 6)" + which, "torque [N m]", p});
    p = csv(0) + " u 't':'" + W + "mu' w l lw 2 lc rgb '#000000' t 'mu (road)'";
    for (std::size_t i = 0; i < runs.size(); ++i)
      p += ", " + csv(i) + " u 't':(column('" + W + "active') > 0 ? column('" + W + "mu_est') : NaN) w l lw 2" + lc(i) + title("mu_hat, " + runs[i].label);
    figs.push_back({"mu" + suffix + ".png", "Road friction mu and estimate mu_hat (paper Fig. 5)" + which, "friction [1]", p});
    p.clear();
    for (std::size_t i = 0; i < runs.size(); ++i) p += (i ? ", " : "") + csv(i) + " u 't':'" + W + "fx' w l lw 2" + lc(i) + title(runs[i].label);
    figs.push_back({"force" + suffix + ".png", "Tire force F_x" + which, "F_x [N]", p});
  }
  if (car) {
    std::string p;
    for (std::size_t i = 0; i < runs.size(); ++i) p += (i ? ", " : "") + csv(i) + " u 't':'yaw_rate' w l lw 2" + lc(i) + title(runs[i].label);
    figs.push_back({"yaw_rate.png", "Yaw rate", "yaw rate [rad/s]", p});
    p.clear();
    for (std::size_t i = 0; i < runs.size(); ++i) p += (i ? ", " : "") + csv(i) + " u 'x':'y' w l lw 2" + lc(i) + title(runs[i].label);
    figs.push_back({"path.png", "Path of the centre of gravity", "y [m] (left)", p});
  }
  std::ostringstream gp;
  gp << "set datafile separator ','\nset key autotitle columnhead\nset terminal pngcairo noenhanced size 1000,560 font 'DejaVu Sans,11'\n"
        "set grid\nset key outside bottom center horizontal\n";
  std::vector<std::string> files;
  for (const auto& f : figs) {
    gp << "set output " << gp_quote((d / "plots" / f.file).string()) << "\n";
    gp << "set title " << gp_quote(sc.name + ": " + f.title) << "\n";
    gp << "set xlabel '" << (f.file == "path.png" ? "x [m]" : "time [s]") << "'\n";
    gp << "set ylabel '" << f.ylabel << "'\n";
    gp << "plot " << f.plot << "\n";
    files.push_back("plots/" + f.file);
  }
  gp << "unset output\n";
  run_gnuplot((d / "plots").string(), "figures.gp", gp.str());
  return files;
}

}  // namespace tl::report
