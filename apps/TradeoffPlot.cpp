#include "apps/TradeoffPlot.h"

#include "apps/VtkDisplay.h"
#include "core/io/TextFile.h"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>

namespace rf::cli {

namespace {

vtkNew<vtkTable> tableOf(const std::vector<const TradeoffPoint*>& points, const std::string& name) {
    vtkNew<vtkTable> table;
    vtkNew<vtkDoubleArray> x, y;
    x->SetName("time (ms)");
    y->SetName(name.c_str());
    table->AddColumn(x);
    table->AddColumn(y);
    table->SetNumberOfRows(vtkIdType(points.size()));
    for (size_t i = 0; i < points.size(); ++i) {
        table->SetValue(vtkIdType(i), 0, points[i]->ms);
        table->SetValue(vtkIdType(i), 1, points[i]->error);
    }
    return table;
}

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
    view->GetRenderWindow()->SetSize(1280, 640);
    view->GetRenderWindow()->SetOffScreenRendering(1);
    vtkNew<vtkChartXY> chart;
    view->GetScene()->AddItem(chart);
    chart->SetTitle(title);
    chart->GetTitleProperties()->SetFontSize(18);
    chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("time per run (ms, median)");
    chart->GetAxis(vtkAxis::LEFT)->SetTitle(yLabel);
    chart->SetShowLegend(true);
    chart->GetLegend()->GetLabelProperties()->SetFontSize(13);
    // Beside the plot area, so it never hides a point.
    chart->GetLegend()->SetInline(false);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);

    // The Pareto front: no other variant is both faster and more accurate.
    std::vector<const TradeoffPoint*> front;
    for (auto& p : points)
        if (p.pareto)
            front.push_back(&p);
    std::sort(front.begin(), front.end(),
              [](const TradeoffPoint* a, const TradeoffPoint* b) { return a->ms < b->ms; });
    std::vector<vtkSmartPointer<vtkTable>> keep;
    if (front.size() > 1) {
        auto table = tableOf(front, yLabel);
        vtkPlot* line = chart->AddPlot(vtkChart::LINE);
        line->SetInputData(table, 0, 1);
        line->SetColor(0, 0, 0, 110);
        line->SetWidth(1.5);
        line->GetPen()->SetLineType(vtkPen::DASH_LINE);
        line->SetLabel("Pareto front");
        keep.push_back(table.Get());
    }
    for (size_t i = 0; i < points.size(); ++i) {
        auto table = tableOf({&points[i]}, yLabel);
        auto* plot = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
        plot->SetInputData(table, 0, 1);
        const unsigned char* c = kColors[i % 10];
        plot->SetColor(c[0], c[1], c[2], 255);
        plot->SetMarkerStyle(points[i].reference ? vtkPlotPoints::CROSS
                             : points[i].pareto  ? vtkPlotPoints::DIAMOND
                                                 : vtkPlotPoints::CIRCLE);
        plot->SetMarkerSize(points[i].reference ? 14 : 11);
        plot->SetLabel(points[i].label + (points[i].pareto ? "  *" : ""));
        keep.push_back(table.Get());
    }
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
