#include "apps/TradeoffPlot.h"

#include "apps/PlotScale.h"
#include "apps/VtkDisplay.h"
#include "core/io/TextFile.h"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkColor.h>
#include <vtkColorSeries.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotBar.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>

namespace rf::cli {

namespace {

// A palette that stays readable on white.
const unsigned char kColors[][3] = {
    {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
    {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};

} // namespace

bool writeTradeoffPlot(const std::vector<TradeoffPoint>& points, const std::string& title,
                       const std::string& yLabel, const std::filesystem::path& file,
                       std::string* why) {
    if (!haveDisplay()) {
        if (why)
            *why = "no X display for VTK's off-screen rendering: run the command under "
                   "xvfb-run -a";
        return false;
    }
    vtkNew<vtkContextView> view;
    view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
    view->GetRenderWindow()->SetSize(1800, 680);
    view->GetRenderWindow()->SetOffScreenRendering(1);
    // Three fifths for the plot and its legend, two for the bars; the gutter holds the bars'
    // variant names.
    vtkNew<vtkChartMatrix> matrix;
    view->GetScene()->AddItem(matrix);
    matrix->SetSize(vtkVector2i(5, 1));
    matrix->SetGutter(vtkVector2f(240.0f, 30.0f));
    matrix->SetBorders(60, 50, 30, 30); // room for the left axis title
    vtkNew<vtkChartXY> chart;
    matrix->SetChart(vtkVector2i(0, 0), chart);
    matrix->SetChartSpan(vtkVector2i(0, 0), vtkVector2i(3, 1));
    chart->SetTitle(title);
    chart->GetTitleProperties()->SetFontSize(18);
    chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("time per run (ms, median and 95 % interval)");
    chart->SetShowLegend(true);
    chart->GetLegend()->GetLabelProperties()->SetFontSize(13);
    chart->GetLegend()->SetInline(false);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);

    // Errors spanning more than two decades on a log axis; a zero error (the reference's) is
    // drawn on the axis' floor, not left out.
    std::vector<double> errors;
    for (const auto& p : points)
        errors.push_back(p.error);
    const PlotScale scale = makePlotScale(errors, 0.0, 1.0);
    const auto shown = [&scale](double error) {
        return scale.log && !(error > 0) ? scale.lo : error;
    };
    vtkAxis* left = chart->GetAxis(vtkAxis::LEFT);
    left->SetTitle(yLabel + (scale.log ? " (log scale)" : ""));
    if (scale.log) {
        left->SetLogScale(true);
        left->SetBehavior(vtkAxis::FIXED);
        left->SetRange(scale.lo, scale.hi);
    }

    // The Pareto front: no other variant is both faster and more accurate.
    std::vector<const TradeoffPoint*> front;
    for (auto& p : points)
        if (p.pareto)
            front.push_back(&p);
    std::sort(front.begin(), front.end(),
              [](const TradeoffPoint* a, const TradeoffPoint* b) { return a->ms < b->ms; });
    std::vector<vtkSmartPointer<vtkTable>> keep;
    const auto table = [&](std::vector<std::pair<double, double>> xy) {
        vtkNew<vtkTable> t;
        vtkNew<vtkDoubleArray> x, y;
        x->SetName("time (ms)");
        y->SetName(yLabel.c_str());
        t->AddColumn(x);
        t->AddColumn(y);
        t->SetNumberOfRows(vtkIdType(xy.size()));
        for (size_t i = 0; i < xy.size(); ++i) {
            t->SetValue(vtkIdType(i), 0, xy[i].first);
            t->SetValue(vtkIdType(i), 1, xy[i].second);
        }
        keep.push_back(t.Get());
        return t.Get();
    };
    if (front.size() > 1) {
        std::vector<std::pair<double, double>> xy;
        for (const auto* p : front)
            xy.emplace_back(p->ms, shown(p->error));
        vtkPlot* line = chart->AddPlot(vtkChart::LINE);
        line->SetInputData(table(xy), 0, 1);
        line->SetColor(0, 0, 0, 110);
        line->SetWidth(1.5);
        line->GetPen()->SetLineType(vtkPen::DASH_LINE);
        line->SetLabel("Pareto front");
    }
    for (size_t i = 0; i < points.size(); ++i) {
        const TradeoffPoint& p = points[i];
        const unsigned char* c = kColors[i % 10];
        if (p.msHi > p.msLo) { // the interval of its median time, through the point
            vtkPlot* bar = chart->AddPlot(vtkChart::LINE);
            bar->SetInputData(table({{p.msLo, shown(p.error)}, {p.msHi, shown(p.error)}}), 0, 1);
            bar->SetColor(c[0], c[1], c[2], 200);
            bar->SetWidth(2.5);
            bar->SetLegendVisibility(false);
        }
        auto* plot = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
        plot->SetInputData(table({{p.ms, shown(p.error)}}), 0, 1);
        plot->SetColor(c[0], c[1], c[2], 255);
        plot->SetMarkerStyle(p.reference ? vtkPlotPoints::CROSS
                             : p.pareto  ? vtkPlotPoints::DIAMOND
                                         : vtkPlotPoints::CIRCLE);
        plot->SetMarkerSize(p.reference ? 14 : 11);
        plot->SetLabel(p.label + (p.pareto ? "  *" : "") +
                       (scale.log && !(p.error > 0) ? "  (error 0, on the axis)" : ""));
    }

    // Beside it: each variant's time, the stages it changes and those it shares stacked.
    vtkNew<vtkChartXY> bars;
    matrix->SetChart(vtkVector2i(3, 0), bars);
    matrix->SetChartSpan(vtkVector2i(3, 0), vtkVector2i(2, 1));
    bars->SetTitle("time per run: changed stages + shared stages (ms, medians)");
    bars->GetTitleProperties()->SetFontSize(14);
    bars->SetShowLegend(true);
    bars->GetLegend()->GetLabelProperties()->SetFontSize(12);
    bars->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    bars->GetLegend()->SetVerticalAlignment(vtkChartLegend::BOTTOM);
    vtkNew<vtkTable> stacked;
    vtkNew<vtkDoubleArray> index, changed, shared;
    index->SetName("variant");
    changed->SetName("changed stages");
    shared->SetName("shared stages");
    stacked->AddColumn(index);
    stacked->AddColumn(changed);
    stacked->AddColumn(shared);
    stacked->SetNumberOfRows(vtkIdType(points.size()));
    vtkNew<vtkDoubleArray> ticks;
    vtkNew<vtkStringArray> names;
    for (size_t i = 0; i < points.size(); ++i) {
        const double row = double(points.size() - 1 - i); // the first variant on top
        stacked->SetValue(vtkIdType(i), 0, row);
        stacked->SetValue(vtkIdType(i), 1, points[i].changedMs);
        stacked->SetValue(vtkIdType(i), 2, points[i].sharedMs);
        ticks->InsertNextValue(row);
        // Long labels keep their end (the value that tells variants apart), whole UTF-8
        // characters only.
        std::string name = points[i].label;
        if (name.size() > 30) {
            size_t from = name.size() - 29;
            while (from < name.size() && (static_cast<unsigned char>(name[from]) & 0xC0) == 0x80)
                ++from;
            name = "…" + name.substr(from);
        }
        names->InsertNextValue(name);
    }
    auto* bar = vtkPlotBar::SafeDownCast(bars->AddPlot(vtkChart::BAR));
    bar->SetOrientation(vtkPlotBar::HORIZONTAL);
    bar->SetInputData(stacked, 0, 1);
    bar->SetInputArray(2, "shared stages");
    vtkNew<vtkColorSeries> series;
    series->ClearColors();
    series->AddColor(vtkColor3ub(214, 39, 40));
    series->AddColor(vtkColor3ub(170, 170, 170));
    bar->SetColorSeries(series);
    bars->GetAxis(vtkAxis::LEFT)->SetCustomTickPositions(ticks, names);
    bars->GetAxis(vtkAxis::LEFT)->SetTitle("");
    bars->GetAxis(vtkAxis::BOTTOM)->SetTitle("ms");
    view->GetRenderWindow()->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(view->GetRenderWindow());
    grab->ReadFrontBufferOff();
    grab->Update();
    vtkNew<vtkPNGWriter> writer;
    writer->WriteToMemoryOn();
    writer->SetInputConnection(grab->GetOutputPort());
    writer->Write();
    vtkUnsignedCharArray* png = writer->GetResult();
    if (writer->GetErrorCode() != 0 || !png || png->GetNumberOfValues() == 0) {
        if (why)
            *why = file.string() + ": cannot encode the plot as PNG";
        return false;
    }
    writeFileChecked(file, std::string_view(reinterpret_cast<const char*>(png->GetPointer(0)),
                                            size_t(png->GetNumberOfValues())));
    return true;
}

} // namespace rf::cli
