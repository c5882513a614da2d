#include "avoidlab/record/record_codec.h"

#include <cstdint>
#include <memory>

#include "avoidlab/common/byte_stream.h"

namespace avoidlab {
namespace {

// Bump when the layout changes; a decoder refuses another version.
constexpr std::uint32_t kFormatVersion = 3;

// Stored columns in declaration order; a group's size before its elements.
class Encoder final : public RecordVisitor {
 public:
  explicit Encoder(std::string& out) : w_(out) {}
  void Integer(const IntegerColumn&, long long& v) override {
    w_.Put(static_cast<std::int64_t>(v));
  }
  void Real(const RealColumn&, double& v) override { w_.Put(v); }
  void Text(const TextColumn&, std::string& v) override { w_.Text(v); }
  void Choice(const ChoiceColumn&, int& index, bool) override {
    w_.Put(static_cast<std::int32_t>(index));
  }
  void DerivedReal(const RealColumn&, double) override {}
  void DerivedFlag(const FlagColumn&, bool) override {}
  void Group(RecordGroup, std::size_t size,
             const std::function<void(std::size_t)>& resize,
             const std::function<void(int)>& element) override {
    if (resize) w_.Size(size);
    for (std::size_t j = 0; j < size; ++j) element(static_cast<int>(j));
  }
  void WithOptional(OptionalColumns, bool& present,
                    const std::function<void()>& columns) override {
    w_.Put(static_cast<std::uint8_t>(present));
    if (present) columns();
  }

 private:
  ByteWriter w_;
};

class Decoder final : public RecordVisitor {
 public:
  explicit Decoder(ByteReader& r) : r_(r) {}
  void Integer(const IntegerColumn&, long long& v) override {
    std::int64_t x = 0;
    Check(r_.Get(x));
    v = x;
  }
  void Real(const RealColumn&, double& v) override { Check(r_.Get(v)); }
  void Text(const TextColumn&, std::string& v) override { Check(r_.Text(v)); }
  void Choice(const ChoiceColumn& c, int& index, bool) override {
    std::int32_t x = 0;
    Check(r_.Get(x) && x >= 0 &&
          x < static_cast<std::int32_t>(c.choices.size()));
    index = ok_ ? x : 0;
  }
  void DerivedReal(const RealColumn&, double) override {}
  void DerivedFlag(const FlagColumn&, bool) override {}
  void Group(RecordGroup, std::size_t size,
             const std::function<void(std::size_t)>& resize,
             const std::function<void(int)>& element) override {
    if (resize) {
      // Each element holds at least one byte, so a corrupt size cannot
      // allocate more than the input.
      Check(r_.Size(size, 1));
      if (!ok_) return;
      resize(size);
    }
    for (std::size_t j = 0; j < size && ok_; ++j) element(static_cast<int>(j));
  }
  void WithOptional(OptionalColumns, bool& present,
                    const std::function<void()>& columns) override {
    std::uint8_t flag = 0;
    Check(r_.Get(flag) && flag <= 1);
    present = ok_ && flag == 1;
    if (present) columns();
  }
  bool ok() const { return ok_; }

 private:
  void Check(bool ok) { ok_ = ok_ && ok; }
  ByteReader& r_;
  bool ok_ = true;
};

// The encoded size of one sample: its reals and the closed-loop byte.
constexpr std::size_t kSampleBytes = kSampleRealFields * sizeof(double) + 1;

void PutSeries(ByteWriter& w, const RunSeries& series) {
  w.Size(series.samples.size());
  for (const std::vector<TrackSample>& track : series.samples) {
    w.Size(track.size());
    for (const TrackSample& s : track) {
      ForEachSampleField(
          s, [&](double v) { w.Put(v); },
          [&](bool b) { w.Put(static_cast<std::uint8_t>(b)); });
    }
  }
  w.Size(series.reference_time.size());
  for (double v : series.reference_time) w.Put(v);
}

bool GetSeries(ByteReader& r, RunSeries& series) {
  std::size_t n = 0;
  if (!r.Size(n, sizeof(std::uint64_t))) return false;
  series.samples.resize(n);
  for (std::vector<TrackSample>& track : series.samples) {
    if (!r.Size(n, kSampleBytes)) return false;
    track.resize(n);
    for (TrackSample& s : track) {
      bool ok = true;
      ForEachSampleField(
          s, [&](double& v) { ok = ok && r.Get(v); },
          [&](bool& b) {
            std::uint8_t x = 0;
            ok = ok && r.Get(x) && x <= 1;
            b = x != 0;
          });
      if (!ok) return false;
    }
  }
  if (!r.Size(n, sizeof(double))) return false;
  series.reference_time.resize(n);
  for (double& v : series.reference_time) {
    if (!r.Get(v)) return false;
  }
  return true;
}

}  // namespace

void EncodeEpisodeResult(const EpisodeResult& result, std::string& out) {
  ByteWriter w(out);
  w.Put(kFormatVersion);
  EpisodeResult copy = result;  // DescribeColumns visits mutable members
  Encoder encoder(out);
  copy.DescribeColumns(encoder);
  w.Put(static_cast<std::uint8_t>(result.series != nullptr));
  if (result.series) PutSeries(w, *result.series);
}

bool DecodeEpisodeResult(std::string_view& in, EpisodeResult& result) {
  ByteReader r(in);
  result = EpisodeResult{};
  std::uint32_t version = 0;
  if (!r.Get(version) || version != kFormatVersion) return false;
  Decoder decoder(r);
  result.DescribeColumns(decoder);
  if (!decoder.ok()) return false;
  std::uint8_t has_series = 0;
  if (!r.Get(has_series) || has_series > 1) return false;
  if (has_series) {
    auto series = std::make_shared<RunSeries>();
    if (!GetSeries(r, *series)) return false;
    result.series = std::move(series);
  }
  in = r.rest();
  return true;
}

}  // namespace avoidlab
